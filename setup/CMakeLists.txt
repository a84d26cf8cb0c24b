# The setup layer (host only): a parsed scene and a stage become the plain SimulationConfig,
# contact table and dt the kernels take; states come back as scene particles and packs.
add_library(rolldem_setup STATIC mixing_rules.cpp simulation_config.cpp stage_physics.cpp state_pack.cpp)
target_include_directories(rolldem_setup PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rolldem_setup PUBLIC rolldem_core rolldem_scene PRIVATE rolldem_warnings)
