# The exact-answer cases (header templates, shared with the tests), `rolldem validate`'s suite and
# records, and the error-vs-time sweep.
add_library(rolldem_validate STATIC validation_record.cpp validation_suite.cpp pareto_front.cpp
  sweep_table.cpp)
target_include_directories(rolldem_validate PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rolldem_validate PUBLIC rolldem_setup PRIVATE rolldem_warnings)
