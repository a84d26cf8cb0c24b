add_library(rolldem_app STATIC run_driver.cpp run_report.cpp series_writer.cpp atomic_file.cpp
  interrupt.cpp run_checkpoint.cpp wait_policy.cpp
  render_command.cpp validate_command.cpp error_vs_time_command.cpp accuracy_report.cpp)
# The benchmark's default wall scene lives in the source tree (examples/validation/).
set_source_files_properties(error_vs_time_command.cpp PROPERTIES COMPILE_DEFINITIONS
  ROLLDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(rolldem_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rolldem_app PUBLIC rolldem_setup rolldem_render rolldem_validate PRIVATE rolldem_warnings)

add_executable(rolldem main.cpp)
target_link_libraries(rolldem PRIVATE rolldem_app CLI11::CLI11 rolldem_warnings)
