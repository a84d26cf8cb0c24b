// The checkpoint file of a run (<output folder>/checkpoint.bin): a header naming the scene,
// the state of the run driver between two steps, and the simulation's state
// (Simulation::write_checkpoint). Written atomically, so the file is always the last complete
// checkpoint. When the run has finished, the file holds only the header, marked finished, so
// that `--resume` skips it.
#pragma once
#include "kernels/types.hpp"
#include "scene/scene.hpp"

#include <cstdint>
#include <functional>
#include <istream>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace rolldem {

struct CheckpointHeader {
  std::string scene_name;
  std::uint64_t fingerprint = 0; // run_fingerprint of the scene that wrote it
  bool finished = false;
  std::string backend; // that wrote it (informative: resuming on another one is allowed)
  int threads = 1;
};

// Where the run driver was between two steps of a stage.
struct RunState {
  int stage = 0;              // index of the stage in progress
  double stage_t0 = 0;        // simulated time at its start
  Vec3 wall_start{0, 0, 0};   // its moved wall's point at its start
  double settle_energy = 0;   // its "settled" kinetic-energy threshold [J]
  double next_output = 0;     // time of the next series.csv row
  double next_checkpoint = 0; // time of the next periodic checkpoint
  double next_frame = 0;      // time of the next PNG frame ...
  int frame_index = 0;        // ... and its number
  int moved_wall = -1;        // the wall whose peak pressure the summary reports
  double peak_pressure = 0;   // of the current push
  double summary_peak_pressure = 0, summary_peak_displacement = 0;
  std::vector<std::string> extra_keys, extra_values; // summary.json entries so far
  std::string pack_path;
  std::uint64_t series_bytes = 0; // length of series.csv at the checkpoint ...
  long series_rows = 0;           // ... and its rows (header excluded)
  long particle_steps = 0;        // work and wall time of the run so far (for summary.json)
  double wall_seconds = 0;
  // The run-time watchdog's counters (summary.json, stage report): checks done, deepest overlap
  // fraction seen in the run and in the current stage, and checks done in the current stage.
  long watchdog_checks = 0, stage_watchdog_checks = 0;
  double max_overlap = 0, stage_max_overlap = 0;
  // VTK frames: the next one's time, and the times of those written (their count numbers the
  // next file).
  double next_vtk = 0;
  std::vector<double> vtk_times;

  template <class Self, class Archive>
  static void fields(Self& s, Archive& ar);
};

// FNV-1a of the scene file's bytes and the --quick flag: a resumed run must use the same
// scene file, unchanged, with the same flag.
std::uint64_t scene_file_hash(const std::string& path, bool quick);
// The fingerprint of one run (the shared stages, or one variant): the file hash, the run's
// name and its initial particles (a variant starts from the pack saved in the output folder).
std::uint64_t run_fingerprint(std::uint64_t file_hash, const scene::Scene& scene);
// The fingerprint of the pack a scene's packing stages make (16 hex digits): its packing recipe
// (scene/packing_recipe.hpp), the particles it starts from, and kPackingCode. A saved pack
// whose "# recipe" header holds it can be reused instead of packing again.
std::string pack_fingerprint(const scene::Scene& scene);

// Writes header, state, then simulation(out), atomically.
void write_run_checkpoint(const std::string& path, const CheckpointHeader& header,
                          const RunState* state,
                          const std::function<void(std::ostream&)>& simulation);
// The header alone; nullopt if there is no file. Throws checkpoint::Error if it is not a
// readable checkpoint.
std::optional<CheckpointHeader> read_checkpoint_header(const std::string& path);
// Header, state, then simulation(in) for the rest.
void read_run_checkpoint(const std::string& path, CheckpointHeader& header, RunState& state,
                         const std::function<void(std::istream&)>& simulation);

} // namespace rolldem
