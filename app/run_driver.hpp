// Runs a scene on one backend: its stages in order (or, with [[variants]], the shared stages
// once and the rest per variant from the saved pack), writing series.csv, summary.json,
// packs, progress and checkpoints (app/run_checkpoint.hpp). Throws Interrupted (app/interrupt.hpp)
// after writing a checkpoint when SIGINT or SIGTERM arrived.
#pragma once
#include "scene/scene.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>

namespace rolldem {
namespace parallel {
class Communicator;
}

// The run-time watchdog stopped the run (kernels/watchdog.hpp); what() is its message, which
// also names the saved failure_state.csv. The app exits with status 3.
class WatchdogError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

struct RunOptions {
  std::string out_dir;
  std::string backend; // printed name
  int threads = 1;
  bool progress = true;
  // With [[variants]]: run only the shared stages (pack) ...
  bool shared_only = false;
  // ... or only this variant, from the pack a previous run saved in out_dir.
  std::string only_variant;
  // The run-time watchdog (on by default; off only to measure its cost).
  bool watchdog = true;
  // Continue from the checkpoints in out_dir (`--resume`): each run (the shared stages, each
  // variant) that finished is skipped, one that was interrupted continues from its checkpoint.
  bool resume = false;
  // With resume (`--from-previous`): a run whose checkpoint.bin is damaged continues from its
  // checkpoint.bin.prev instead (the damaged one is kept as checkpoint.bin.damaged).
  bool from_previous = false;
  // Pack again even when the saved pack's recipe matches the scene (`--repack`).
  bool repack = false;
  // scene_file_hash of the scene file: checkpoints record it, resuming checks it.
  std::uint64_t scene_hash = 0;
  // With [[variants]]: each variant's push from this many packs (`--ensemble N`): the saved
  // pack, and N - 1 copies with every centre jittered by up to `jitter` m (seed = member
  // number), in <variant>/member_<k>/; <variant>/ensemble.csv and ensemble_series.csv hold
  // the members' peak statistics and mean P curve (app/ensemble_output.hpp).
  int ensemble = 1;
  double jitter = 1e-9;
  // `--ensemble-packs independent`: members 1..N-1 push from their own deposits instead (the
  // packing stages with [generate] seed + k, saved in out_dir/pack_<k>/).
  bool independent_packs = false;
  // A run on several MPI ranks (`mpirun -np N rolldem run`, docs/mpi.md): every rank runs its
  // sub-domain of every Simulation through this communicator; null on one rank. Every rank
  // computes the same outputs (reductions and gathers); only the one that `draws` renders
  // frames and stills, and main.cpp points the others' out_dir at a scratch folder.
  parallel::Communicator* comm = nullptr;
  bool draws = true;
};

struct RunSummary {
  long steps = 0;
  int particles = 0;
  double dt = 0;
  double wall_seconds = 0;
  double ns_per_particle_step = 0;
  double peak_pressure = 0;     // eq. (6) on the last moved wall [N/m]
  double peak_displacement = 0; // that wall's displacement at the peak [m]
};

// Throws scene::SceneError for scene problems found late, WatchdogError when the watchdog stops
// the run.
template <class ExecSpace>
RunSummary run_scene(const scene::Scene& scene, const RunOptions& options);

} // namespace rolldem
