# The engine: kernels templated on the execution space and the precision, instantiated once per
# backend and precision in its own translation unit (generated from simulation_instance.cpp.in),
# and the Hooke law's force kernels per backend and precision in another (hooke_instance.cpp.in).
# Depends on Kokkos only: no scene/, setup/, app/ or render/ header is included here (setup/
# turns a scene into a SimulationConfig).
set(ROLLDEM_PRECISIONS "double;mixed;float" CACHE STRING
    "Precisions compiled in (kernels/precision.hpp); double is always built")
set(instances "")
set(policy_double DoublePrecision)
set(policy_mixed MixedPrecision)
set(policy_float FloatPrecision)
set(precisions double)
foreach(p IN LISTS ROLLDEM_PRECISIONS)
  if(NOT p MATCHES "^(double|mixed|float)$")
    message(FATAL_ERROR "ROLLDEM_PRECISIONS: unknown precision '${p}' (double, mixed, float)")
  endif()
  list(APPEND precisions ${p})
endforeach()
list(REMOVE_DUPLICATES precisions)
# Device backends are instantiated when the Kokkos in use has them (Kokkos_DEVICES, set by its
# CMake config in 3.4 and 4.x alike); the whole project is then compiled by Kokkos's compiler
# (nvcc_wrapper for CUDA: scripts/check_cuda_build.sh).
set(backends serial openmp)
if("CUDA" IN_LIST Kokkos_DEVICES)
  list(APPEND backends cuda)
endif()
foreach(backend IN LISTS backends)
  if(backend STREQUAL serial)
    set(ROLLDEM_SPACE Kokkos::Serial)
    set(ROLLDEM_GUARD 1)
  elseif(backend STREQUAL openmp)
    set(ROLLDEM_SPACE Kokkos::OpenMP)
    set(ROLLDEM_GUARD "defined(KOKKOS_ENABLE_OPENMP)")
  else()
    set(ROLLDEM_SPACE Kokkos::Cuda)
    set(ROLLDEM_GUARD "defined(KOKKOS_ENABLE_CUDA)")
  endif()
  foreach(p IN LISTS precisions)
    set(ROLLDEM_POLICY ${policy_${p}})
    set(out ${CMAKE_CURRENT_BINARY_DIR}/simulation_${backend}_${p}.cpp)
    configure_file(simulation_instance.cpp.in ${out} @ONLY)
    list(APPEND instances ${out})
    # The Hooke law's force kernels: a unit of their own (force_dispatch.hpp), compiled beside it.
    set(out ${CMAKE_CURRENT_BINARY_DIR}/simulation_${backend}_${p}_hooke.cpp)
    configure_file(hooke_instance.cpp.in ${out} @ONLY)
    list(APPEND instances ${out})
  endforeach()
endforeach()

add_library(rolldem_core STATIC
  restitution.cpp contact_table.cpp time_step.cpp watchdog_rules.cpp ${instances})
target_include_directories(rolldem_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rolldem_core PUBLIC Kokkos::kokkos PRIVATE rolldem_warnings)
# Which precisions the run driver may ask for (precision_built, kernels/precision.hpp).
foreach(p mixed float)
  if(p IN_LIST precisions)
    string(TOUPPER ${p} P)
    target_compile_definitions(rolldem_core PUBLIC ROLLDEM_WITH_${P}=1)
  endif()
endforeach()
