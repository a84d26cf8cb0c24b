# The scene library's sources, one list for the library (scene/CMakeLists.txt) and the
# scene-parser fuzzer (fuzz/CMakeLists.txt), so a new file cannot be missing from either.
set(ROLLDEM_SCENE_SOURCES parse_scene.cpp toml_reader.cpp quick_overlay.cpp read_sections.cpp
  particle_sources.cpp validate_geometry.cpp pack_io.cpp generate_particles.cpp memory_check.cpp
  toml_characters.cpp packing_recipe.cpp pack_jitter.cpp size_distribution.cpp
  read_parallel.cpp read_profiles.cpp plausibility.cpp lammps_data.cpp
  read_groups.cpp)
