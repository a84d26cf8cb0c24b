//! Where things were written in a scene file, kept after its TOML tree is gone: the section
//! readers (read_sections.hpp) fill a SourceLocations, and the steps after them
//! (particle_sources.hpp) use it to point their messages at the right line and column.
//! Plain data: no toml++ here.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rolldem::scene {

//! A position in the scene file; line 0 = unknown (messages then carry no position).
struct Location {
  std::uint32_t line = 0;
  std::uint32_t column = 0;
};

//! Where a pack particle's row is in its pack file (scene/pack_io.hpp): line, and the column
//! where each of its fields starts (id, name, material, radius, x, y, z, vx, vy, vz, wx, wy, wz,
//! and, in a pack with image counters, ix, iy, iz), all from 1 (0: a field the row lacks).
struct PackRow {
  int line = 0;
  std::array<int, 16> column{};
};

//! The nodes that messages after the section readers point at.
struct SourceLocations {
  std::vector<Location> particle_positions; //!< position of each [[particles]] entry, in order
  Location particles;                       //!< the `particles` key's value (unknown if absent)
  Location generate;                        //!< the [generate] table
  Location pack_file;                       //!< [pack] file's value
  Location domain_max;                      //!< simulation.domain_max's value
  Location periodic;                        //!< simulation.periodic's value
  //! A probe whose particle is not in [[particles]]: resolved once the pack is loaded.
  struct ProbeParticle {
    std::size_t probe;
    Location where;
  };
  std::vector<ProbeParticle> probe_particles;
  //! The [pack] particles' rows in the pack file (set when the pack is read).
  std::vector<PackRow> pack_rows;
};

} // namespace rolldem::scene
