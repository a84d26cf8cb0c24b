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

} // namespace rolldem::vtk
