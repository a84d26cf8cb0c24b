// Pack files: a settled state saved by one run and loaded by another ([pack] file = ...).
// Text CSV with 17 significant digits, so a save/load round trip is exact. write_pack ends the
// file with "# checksum rolldem-hash64 <16 hex digits>", the hash (scene/checksum.hpp) of every
// byte before that line; read_pack checks it when present (a pack written by hand, without it,
// still loads). A pack whose particles all have image == {0, 0, 0} has the 13 columns of
// docs/outputs.md; one with any non-zero image counter has three more at the end, ix,iy,iz
// (whole numbers), and read_pack reads either.
#pragma once
#include "scene.hpp"
#include "source_locations.hpp"

#include <array>
#include <string>
#include <vector>

namespace rolldem::scene {

struct Pack {
  std::string scene_name;                           // scene that wrote it
  double time = 0;                                  // simulated time when written
  std::vector<Particle> particles;                  // material given by name
  std::vector<std::pair<std::string, Vec3d>> walls; // wall name -> point when written (walls move)
  std::string recipe; // fingerprint of what made it (app/run_checkpoint.hpp), hex; may be empty
  std::string path;   // read_pack: the file, and each particle's row in it
  std::vector<PackRow> rows;
};

// "<path>:<line>:<column>" of field `field` (0 id .. 12 wz, 13 ix .. 15 iz) of pack particle k.
std::string pack_place(const Pack& pack, std::size_t k, int field);

// Writes atomically (temporary file + rename).
void write_pack(const std::string& path, const Pack& pack);

// Throws SceneError "<file>:<line>:<column>: what" on any malformed content: a line that is
// not a pack's, a number that does not parse or is not finite, a radius that is not > 0, an id
// that is not a whole number or repeats an earlier one, an image counter (ix, iy, iz) that is not
// a whole number in int's range, a "# checksum" line that is not the last or does not match the
// bytes before it, fewer rows than "# particles" says.
Pack read_pack(const std::string& path);

} // namespace rolldem::scene
