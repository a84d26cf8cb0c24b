add_executable(rolldem main.cpp)
target_link_libraries(rolldem PRIVATE rolldem_core rolldem_scene CLI11::CLI11 rolldem_warnings)
