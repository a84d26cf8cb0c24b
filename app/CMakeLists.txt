add_library(rolldem_app STATIC run_driver.cpp run_report.cpp series_writer.cpp atomic_file.cpp
  interrupt.cpp run_checkpoint.cpp wait_policy.cpp
  render_command.cpp validate_command.cpp error_vs_time_command.cpp accuracy_report.cpp
  version_info.cpp backends_command.cpp pressure_series.cpp ensemble_output.cpp
  vtk_polydata.cpp vtk_collection.cpp import_command.cpp profiles_output.cpp)
# The benchmark's default wall scene lives in the source tree (examples/validation/).
set_source_files_properties(error_vs_time_command.cpp PROPERTIES COMPILE_DEFINITIONS
  ROLLDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(rolldem_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rolldem_app PUBLIC rolldem_setup rolldem_render rolldem_validate rolldem_parallel PRIVATE rolldem_warnings)
# With ROLLDEM_MPI the app links the MPI layer (`rolldem --version` names the MPI library);
# without it nothing of MPI is linked.
if(ROLLDEM_MPI)
  target_sources(rolldem_app PRIVATE mpi_run.cpp)
  target_link_libraries(rolldem_app PUBLIC rolldem_parallel_mpi)
endif()

add_executable(rolldem main.cpp)
target_link_libraries(rolldem PRIVATE rolldem_app CLI11::CLI11 rolldem_warnings)

# `rolldem --version`: the git commit, refreshed at every build (rewritten only when it changed).
add_custom_target(rolldem_git_commit ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/rolldem_git_commit.h
          -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/rolldem_git_commit.h)
add_dependencies(rolldem_app rolldem_git_commit)
target_include_directories(rolldem_app PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
set_source_files_properties(version_info.cpp PROPERTIES COMPILE_DEFINITIONS ROLLDEM_VERSION="${PROJECT_VERSION}")

# `cmake --install build --prefix P`: P/bin/rolldem and P/share/rolldem/{examples,docs,README.md},
# and the plotting scripts of Figs. 1 and 5 (with the awk file plot_fig1.sh reads beside it).
install(TARGETS rolldem RUNTIME DESTINATION bin)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_fig1.sh ${PROJECT_SOURCE_DIR}/scripts/plot_fig5.sh
        DESTINATION share/rolldem/scripts)
install(FILES ${PROJECT_SOURCE_DIR}/scripts/exact_rolling.awk DESTINATION share/rolldem/scripts)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/ DESTINATION share/rolldem/examples)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION share/rolldem/docs)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION share/rolldem)
