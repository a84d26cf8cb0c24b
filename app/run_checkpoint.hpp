// The checkpoint file of a run (<output folder>/checkpoint.bin): a header naming the scene,
// the state of the run driver between two steps, and the simulation's state
// (Simulation::write_checkpoint), then a trailer: the tag "RDHASH64" and the rolldem-hash64
// (scene/checksum.hpp) of every byte before it. Written atomically, so the file is always the
// last complete checkpoint; the one it replaces is kept as checkpoint.bin.prev. Reading checks
// the checksum before anything else: a damaged file (a changed byte, a cut) is refused with
// DamagedCheckpoint before any of it is used. When the run has finished, the file holds only
// the header, marked finished, so that `--resume` skips it.
#pragma once
#include "kernels/checkpoint.hpp"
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
  double time = 0; // simulated time and step of the state (informative: messages)
  long step = 0;
};

// A checkpoint file whose checksum does not match its contents, or that is cut short: what()
// names the file and says it is damaged.
class DamagedCheckpoint : public checkpoint::Error {
public:
  using checkpoint::Error::Error;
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
  std::uint64_t series_bytes = 0;   // length of series.csv at the checkpoint ...
  long series_rows = 0;             // ... its rows (header excluded) ...
  std::uint64_t series_hash = 0;    // ... and the rolldem-hash64 of those bytes
  std::uint64_t profiles_bytes = 0; // profiles.csv likewise ([profiles]; 0 without)
  long profiles_rows = 0;
  std::uint64_t profiles_hash = 0;
  long particle_steps = 0; // work and wall time of the run so far (for summary.json)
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

// The previous checkpoint, kept beside the current one.
inline std::string previous_checkpoint_path(const std::string& path) {
  return path + ".prev";
}

// Writes header, state, simulation(out), then the checksum, atomically; an existing file at
// `path` becomes previous_checkpoint_path(path) (a hard link) just before the new one is
// renamed over it, so that at every moment `path` is a complete checkpoint. `before_rename`
// (a test's hook) runs after that, just before the rename.
void write_run_checkpoint(const std::string& path, const CheckpointHeader& header,
                          const RunState* state,
                          const std::function<void(std::ostream&)>& simulation,
                          const std::function<void()>& before_rename = {});
// Throws DamagedCheckpoint unless the file's checksum matches its contents; checkpoint::Error
// if it is a checkpoint of another format version or not a checkpoint at all.
void verify_checkpoint(const std::string& path);
// The header alone (the checksum verified first); nullopt if there is no file.
std::optional<CheckpointHeader> read_checkpoint_header(const std::string& path);
// Verifies the checksum, then reads header, state, and simulation(in) for the rest; the
// simulation must read exactly up to the trailer.
void read_run_checkpoint(const std::string& path, CheckpointHeader& header, RunState& state,
                         const std::function<void(std::istream&)>& simulation);
// Removes the checkpoint at `path`, its previous one, left-over temporary files and a damaged
// one kept aside by --from-previous (a new run into the folder must not resume from them later).
void remove_run_checkpoints(const std::string& path);

} // namespace rolldem
