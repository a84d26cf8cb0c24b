# The engine: header-only kernels templated on the execution space, plus host-side set-up code.
add_library(rolldem_core STATIC restitution.cpp contact_table.cpp)
target_include_directories(rolldem_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rolldem_core PUBLIC Kokkos::kokkos rolldem_scene PRIVATE rolldem_warnings)
