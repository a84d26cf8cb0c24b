// A ParaView time series (.pvd, a VTK "Collection"): one DataSet line per file with its
// simulated time, so File > Open of the .pvd loads every frame with its time in one step.
// Rewritten whole after each frame, atomically, so an interrupted run leaves a valid series of
// the frames written so far.
#pragma once
#include <string>
#include <vector>

namespace rolldem::vtk {

struct CollectionEntry {
  double time = 0;  // simulated time [s]
  std::string file; // relative to the .pvd's folder, e.g. "vtk/particles_00000.vtp"
};

std::string collection_xml(const std::vector<CollectionEntry>& entries);
//! collection_xml(entries) into `path`, atomically (app/atomic_file.hpp).
void write_collection(const std::string& path, const std::vector<CollectionEntry>& entries);
//! Before a resumed run rewrites `path` with `entries` (the frames its checkpoint recorded):
//! the file must be collection_xml of those entries followed by any number of later frames'
//! DataSet lines (frames written after the checkpoint), and each entry's file (relative to the
//! .pvd's folder) a complete VTK file. Throws checkpoint::Error "PATH:LINE:COLUMN: ..." (or
//! naming the missing or cut file) otherwise; changes nothing.
void check_collection(const std::string& path, const std::vector<CollectionEntry>& entries);

} // namespace rolldem::vtk
