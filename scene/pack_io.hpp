// Pack files: a settled state saved by one run and loaded by another ([pack] file = ...).
// Text CSV with 17 significant digits, so a save/load round trip is exact.
#pragma once
#include "scene.hpp"

#include <string>
#include <vector>

namespace rolldem::scene {

struct Pack {
  std::string scene_name;                           // scene that wrote it
  double time = 0;                                  // simulated time when written
  std::vector<Particle> particles;                  // material given by name
  std::vector<std::pair<std::string, Vec3d>> walls; // wall name -> point when written (walls move)
  std::string recipe; // fingerprint of what made it (app/run_checkpoint.hpp), hex; may be empty
};

// Writes atomically (temporary file + rename).
void write_pack(const std::string& path, const Pack& pack);

// Throws SceneError naming the file and line on any malformed content.
Pack read_pack(const std::string& path);

} // namespace rolldem::scene
