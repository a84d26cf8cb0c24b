add_library(rolldem_scene STATIC parse_scene.cpp toml_reader.cpp quick_overlay.cpp read_sections.cpp
  particle_sources.cpp validate_geometry.cpp pack_io.cpp generate_particles.cpp memory_check.cpp
  toml_characters.cpp packing_recipe.cpp)
target_include_directories(rolldem_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rolldem_scene PUBLIC rolldem_warnings PRIVATE tomlplusplus::tomlplusplus)
