# The engine: kernels templated on the execution space, instantiated once per backend in its
# own translation unit (simulation_<backend>.cpp). Depends on Kokkos only: no scene/, setup/,
# app/ or render/ header is included here (setup/ turns a scene into a SimulationConfig).
add_library(rolldem_core STATIC
  restitution.cpp contact_table.cpp time_step.cpp watchdog_rules.cpp simulation_serial.cpp simulation_openmp.cpp)
target_include_directories(rolldem_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rolldem_core PUBLIC Kokkos::kokkos PRIVATE rolldem_warnings)
