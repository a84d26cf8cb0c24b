# Kernel tests are GoogleTest typed tests over every Kokkos backend enabled in the linked
# Kokkos (tests/backends.hpp); host tests need no Kokkos.
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)

add_library(rolldem_test_main STATIC kokkos_test_main.cpp)
target_link_libraries(rolldem_test_main PUBLIC rolldem_core GTest::gtest)

function(rolldem_add_kernel_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE rolldem_test_main rolldem_warnings)
  add_test(NAME ${name} COMMAND ${name})
endfunction()

function(rolldem_add_host_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main rolldem_warnings)
  add_test(NAME ${name} COMMAND ${name})
endfunction()

# One line per test program (append yours):
rolldem_add_host_test(test_scene test_scene.cpp)
target_link_libraries(test_scene PRIVATE rolldem_scene)
target_compile_definitions(test_scene PRIVATE ROLLDEM_TEST_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes")
rolldem_add_kernel_test(test_render test_render.cpp)
target_link_libraries(test_render PRIVATE rolldem_render)
rolldem_add_kernel_test(test_contact_law test_contact_law.cpp)
rolldem_add_kernel_test(test_stages test_stages.cpp)
target_link_libraries(test_stages PRIVATE rolldem_app)
rolldem_add_kernel_test(test_collision test_collision.cpp)
rolldem_add_kernel_test(test_neighbor_list test_neighbor_list.cpp)
rolldem_add_kernel_test(test_integrator test_integrator.cpp)
rolldem_add_kernel_test(test_rolling_sphere test_rolling_sphere.cpp)
rolldem_add_kernel_test(test_backends_agree test_backends_agree.cpp)
rolldem_add_kernel_test(test_force_scatter test_force_scatter.cpp)
# End to end: the retaining-wall experiment on its --quick settings (label slow: not under sanitizers).
add_test(NAME quick_push COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_quick_push.sh $<TARGET_FILE:rolldem> ${PROJECT_SOURCE_DIR})
set_tests_properties(quick_push PROPERTIES LABELS slow TIMEOUT 900)
rolldem_add_kernel_test(test_checkpoint test_checkpoint.cpp)
# Interrupted runs (SIGTERM, SIGKILL, SIGINT) resume to byte-identical outputs (Serial). About
# 25 s in Release, but seven runs take over 15 min under the sanitizers: label slow, as above.
add_test(NAME resume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_resume.sh $<TARGET_FILE:rolldem> ${PROJECT_SOURCE_DIR})
set_tests_properties(resume PROPERTIES LABELS slow TIMEOUT 600)
rolldem_add_host_test(test_run_checkpoint test_run_checkpoint.cpp)
target_link_libraries(test_run_checkpoint PRIVATE rolldem_app)
