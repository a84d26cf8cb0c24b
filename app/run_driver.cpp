#include "app/run_driver.hpp"

#include "app/accuracy_report.hpp"
#include "app/atomic_file.hpp"
#include "app/checkpoint_policy.hpp"
#include "app/ensemble_output.hpp"
#include "app/frame_writer.hpp"
#include "app/interrupt.hpp"
#include "app/profiles_output.hpp"
#include "app/profiling_region.hpp"
#include "app/progress_meter.hpp"
#include "app/run_checkpoint.hpp"
#include "app/run_guard.hpp"
#include "app/run_report.hpp"
#include "app/series_output.hpp"
#include "app/stage_plan.hpp"
#include "app/vtk_output.hpp"
#include "kernels/checkpoint.hpp"
#include "kernels/force_dispatch.hpp"
#include "kernels/simulation.hpp"
#include "parallel/sub_domain_run.hpp"
#include "scene/generate_particles.hpp"
#include "scene/pack_io.hpp"
#include "scene/pack_jitter.hpp"
#include "setup/simulation_config.hpp"
#include "setup/stage_physics.hpp"
#include "setup/state_pack.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

namespace rolldem {
namespace {

const char* until_name(scene::Stage::Until u) {
  switch (u) {
  case scene::Stage::Until::Settled:
    return "settled";
  case scene::Stage::Until::WallDisplacement:
    return "wall_displacement";
  default:
    return "time";
  }
}

// The widest skin any stage uses (the decomposition's interaction range).
inline double widest_skin(const scene::Scene& scene) {
  double skin = scene.simulation.skin_fraction;
  for (const auto& st : effective_stages(scene))
    if (st.skin_fraction)
      skin = std::max(skin, *st.skin_fraction);
  return skin;
}

// The sub-domain of this rank, on several ranks (null on one); a decomposition that cannot run
// is a scene error (exit status 2, before any step).
template <class ExecSpace, class P>
std::shared_ptr<parallel::SubDomainRun<ExecSpace, P>> sub_domain_of(const scene::Scene& scene,
                                                                    const RunOptions& options) {
  if (!options.comm)
    return nullptr;
  try {
    auto run = std::make_shared<parallel::SubDomainRun<ExecSpace, P>>(
        *options.comm, parallel::decompose(simulation_config(scene), options.comm->size(),
                                           scene.parallel.ranks_grid, widest_skin(scene),
                                           scene.parallel.ranks_grid_where));
    run->set_rebalance(scene.parallel.rebalance_above);
    return run;
  } catch (const parallel::DecompositionError& e) {
    throw scene::SceneError(e.what());
  }
}

//! One run (the shared stages, or one variant) in one output folder: its stages in order, each
//! a loop of steps with its outputs (series rows, PNG frames), the watchdog, checkpoints and a
//! progress line; then summary.json.
template <class ExecSpace, class P>
class StageRunner {
public:
  StageRunner(const scene::Scene& scene, const std::string& dir, const RunOptions& options)
      : scene_(scene), dir_(dir), options_(options),
        link_(sub_domain_of<ExecSpace, P>(scene, options)),
        sim_(simulation_config(scene), ExecSpace(), link_),
        guard_(sim_, scene, dir, options.watchdog), series_(sim_, scene), profiles_(sim_, scene),
        vtk_(sim_, scene, dir, options.draws),
        checkpoints_(scene.output.checkpoint_every, scene.output.checkpoint_wall_seconds),
        fingerprint_(run_fingerprint(options.scene_hash, scene)),
        sizes_(generated_size_report(scene)) {
    std::filesystem::create_directories(dir_);
    // Fitted to the initial state, also when resuming: a resumed run draws the same frames.
    frames_ = std::make_unique<FrameWriter<ExecSpace, P>>(sim_, scene_.render, dir_, options.draws);
  }

  const Simulation<ExecSpace, P>& simulation() const { return sim_; }
  std::string checkpoint_path() const { return dir_ + "/checkpoint.bin"; }

  //! With --resume: true if this run's checkpoint says it finished (its outputs are complete).
  bool already_finished() {
    if (!options_.resume)
      return false;
    const auto h = resume_header();
    return h && h->finished;
  }

  RunSummary run(const std::vector<scene::Stage>& stages) {
    if (const int sig = agreed_interrupt())
      throw Interrupted(sig, "stopped by " + signal_name(sig) + " before " + dir_ +
                                 " started (nothing to keep there)");
    std::optional<StageRun> resumed;
    if (options_.resume)
      resumed = resume(stages);
    if (!resumed) {
      remove_run_checkpoints(checkpoint_path()); // a stale one must not be resumed later
      series_.create(dir_ + "/series.csv");
      profiles_.create(dir_ + "/profiles.csv"); // with [profiles] only
      checkpoints_.start(sim_.time());
    }
    std::fprintf(stderr, "rolldem: scene %s -> %s: %d particles, backend %s, %d thread(s)\n",
                 scene_.name.c_str(), dir_.c_str(), particles(), options_.backend.c_str(),
                 options_.threads);
    print_accuracy(scene_.simulation);
    if (sizes_)
      print_size_report(*sizes_);
    segment_start_ = std::chrono::steady_clock::now();
    checkpoints_.start_clock();
    const size_t first = resumed ? static_cast<size_t>(resumed->index) : 0;
    for (size_t k = first; k < stages.size(); ++k) {
      const ProfilingRegion region("rolldem::stage " + stages[k].name);
      const StageRun run =
          resumed && k == first ? *resumed : begin_stage(stages[k], static_cast<int>(k));
      run_stage(stages[k], run);
      end_stage(stages[k], run);
    }
    Kokkos::fence();
    return finish();
  }

  //! Once every output of this run is written: --resume then skips it.
  void mark_finished() { write_run_checkpoint(checkpoint_path(), header(true), nullptr, {}); }

  //! The current state as a pack file (particles and the walls' current points).
  void write_state(const std::string& path) const {
    scene::write_pack(path, state_pack(scene_, sim_.time(), sim_.snapshot(), wall_points()));
  }

private:
  //! What the step loop of a stage needs besides the simulation (saved in checkpoints).
  struct StageRun {
    int index;
    double t0;            // simulated time at the stage's start
    Vec3 wall_start;      // the moved wall's point then
    double settle_energy; // "settled" threshold [J]
  };

  //! The stage's loop: the algorithm of a step and what follows it.
  void run_stage(const scene::Stage& st, const StageRun& run) {
    const StagePlan plan(scene_, st, run.t0, run.wall_start);
    ProgressMeter progress(st.name, sim_.steps(), options_.progress);
    bool done = false;
    settled_ = false;
    while (!done) {
      plan.drive_wall(sim_);
      done = plan.last_step(sim_);
      const bool row = done || series_.due_after_step(sim_);
      sim_.step(row); // a row needs the step's wall loads
      particle_steps_ += sim_.n();
      const bool frame = frames_->due(sim_.time()) || (done && frames_->enabled());
      const bool vtk = vtk_.due(sim_.time()) || (done && vtk_.enabled());
      // Always before anything is written, and every kWatchdogEvery steps.
      if (row || frame || vtk || sim_.steps() % kWatchdogEvery == 0)
        guard_.check(sim_);
      if (frame)
        frames_->write(sim_);
      if (vtk)
        vtk_.write(sim_);
      if (row) {
        const double ke = series_.write_row(sim_, run.index);
        profiles_.write_rows(sim_);
        if (plan.settles() && ke < run.settle_energy)
          settled_ = done = true;
      }
      // A stage's last step is never checkpointed: a signal then stops the next stage after its
      // first step (or, after the last stage, lets the run finish).
      if (!done)
        checkpoint_if_due(st, run, progress);
      progress.update(sim_.time(), sim_.steps(), sim_.n(), plan.steps_left(sim_),
                      plan.wall_steps_left(sim_), plan.settles());
    }
    progress.finish();
    if (plan.wall >= 0)
      sim_.set_wall_velocity(plan.wall, {0, 0, 0});
    stage_seconds_ = progress.seconds();
  }

  //! The stage's set-up (its physics, trim, reference), its first row and frame.
  StageRun begin_stage(const scene::Stage& st, int index) {
    if (st.remove_above) {
      const int removed = sim_.remove_above(*st.remove_above);
      std::fprintf(stderr, "[%s] removed %d particles with z > %g m, %d remain\n", st.name.c_str(),
                   removed, *st.remove_above, particles());
      summary_entries_["removed_particles"] = num("%.0f", removed);
    }
    if (st.reset_reference)
      sim_.reset_reference();
    sim_.set_contact_table(stage_contact_table(scene_, st));
    sim_.set_dt(stage_dt(scene_, st));
    sim_.set_damping_rate(st.damping_rate);
    sim_.set_skin_fraction(st.skin_fraction ? *st.skin_fraction : scene_.simulation.skin_fraction);
    // New physics: a new energy baseline (the state itself passed the previous stage's last
    // check, or the scene's validation).
    guard_.begin_stage(sim_.rayleigh_dt() / std::sqrt(st.modulus_scale), st.name);
    const double g = std::sqrt(scene_.simulation.gravity[0] * scene_.simulation.gravity[0] +
                               scene_.simulation.gravity[1] * scene_.simulation.gravity[1] +
                               scene_.simulation.gravity[2] * scene_.simulation.gravity[2]);
    const PackStats stats = pack_stats(scene_particles(sim_.snapshot(), scene_), scene_);
    const double settle_energy = st.settle_ratio * stats.sum_m_d * (g > 0 ? g : 1.0);
    const StagePlan plan(scene_, st, sim_.time(), Vec3{0, 0, 0});
    const Vec3 wall_start = plan.wall >= 0 ? sim_.walls().w[plan.wall].point : Vec3{0, 0, 0};

    // The kernel the stage's steps use: a stage that moves a wall switches to the moving-wall
    // instantiation at its first step (Simulation::set_wall_velocity), after this line.
    SceneFeatures features = sim_.features();
    features.moving_walls |= plan.wall >= 0 && plan.speed > 0;
    std::fprintf(stderr, "[%s] stage %d: until %s, dt = %.4g s, kernel %s\n", st.name.c_str(),
                 index, until_name(st.until), sim_.dt(),
                 force_kernel_name(features, P::tag).c_str());
    if (plan.wall >= 0 && plan.speed > 0) {
      const double inertial = inertial_number(stats, plan.speed, g, scene_);
      std::fprintf(stderr, "[%s] wall %s at %.4g m/s (ramp %.3g s): inertial number I = %.2e\n",
                   st.name.c_str(), st.move_wall.c_str(), plan.speed, st.ramp_time, inertial);
      summary_entries_["inertial_number"] = num("%.4e", inertial);
      series_.track_wall(plan.wall);
    }
    if (series_.due_now(sim_)) {
      series_.write_row(sim_, index); // row at the stage's start
      profiles_.write_rows(sim_);
    }
    if (frames_->due(sim_.time()))
      frames_->write(sim_);
    if (vtk_.due(sim_.time()))
      vtk_.write(sim_);
    return {index, sim_.time(), wall_start, settle_energy};
  }

  //! The stage's end: its reports, and its pack if it saves one.
  void end_stage(const scene::Stage& st, const StageRun& run) {
    if (st.until == scene::Stage::Until::Settled)
      std::fprintf(stderr, "[%s] %s at t = %.4f s (kinetic energy %.3e J, threshold %.3e J)\n",
                   st.name.c_str(), settled_ ? "settled" : "WARNING: not settled within duration",
                   sim_.time(), sim_.kinetic_energy(), run.settle_energy);
    guard_.end_stage(st.name, stage_seconds_, summary_entries_);
    if (!st.save_pack.empty()) {
      const ProfilingRegion region("rolldem::save_pack");
      const std::string path = dir_ + "/" + st.save_pack;
      scene::Pack pack = state_pack(scene_, sim_.time(), sim_.snapshot(), wall_points());
      pack.recipe = pack_fingerprint(scene_);
      scene::write_pack(path, pack);
      pack_path_ = path;
      report_pack(st.name, path, pack.particles, scene_, summary_entries_);
    }
  }

  std::vector<Vec3> wall_points() const {
    std::vector<Vec3> points;
    for (int w = 0; w < sim_.walls().n; ++w)
      points.push_back(sim_.walls().w[w].point);
    return points;
  }

  double wall_seconds() const {
    return previous_wall_seconds_ +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - segment_start_).count();
  }

  // --- checkpoints ------------------------------------------------------------------------

  //! The signal received, by this rank or, on several ranks, by any (collective there).
  int agreed_interrupt() const {
    const int sig = pending_interrupt();
    return options_.comm ? static_cast<int>(options_.comm->max(sig)) : sig;
  }

  CheckpointHeader header(bool finished) const {
    return {scene_.name,      fingerprint_, finished,    options_.backend,
            options_.threads, sim_.time(),  sim_.steps()};
  }

  void check_header(const CheckpointHeader& h) const {
    const std::string path = checkpoint_path();
    if (h.scene_name != scene_.name)
      throw scene::SceneError(path + " was written by scene \"" + h.scene_name + "\", not \"" +
                              scene_.name + "\"");
    if (h.fingerprint != fingerprint_)
      throw scene::SceneError(path + " was written for another version of scene \"" + scene_.name +
                              "\" (the scene file, --quick, or the pack it starts from differ); "
                              "run without --resume to start again");
  }

  //! A checkpoint after this step if the policy says one is due; on SIGINT/SIGTERM the run
  //! then stops.
  void checkpoint_if_due(const scene::Stage& st, const StageRun& run,
                         const ProgressMeter& progress) {
    int sig = pending_interrupt();
    bool due = checkpoints_.due(sim_.time(), sim_.dt(), sig != 0);
    if (options_.comm) {
      // Every rank writes its part of one checkpoint at the same step: a signal or the wall
      // clock may reach one rank first. One reduction: the largest signal, and whether any is due.
      const double agreed = options_.comm->max(2.0 * sig + (due ? 1 : 0));
      sig = static_cast<int>(agreed) / 2;
      due = agreed > 0;
    }
    if (!due)
      return;
    guard_.check(sim_, true); // no checkpoint of a state the watchdog rejects
    const auto c0 = std::chrono::steady_clock::now();
    write_checkpoint(run);
    checkpoints_.written();
    if (options_.progress || sig) {
      std::error_code ec;
      const double mb =
          static_cast<double>(std::filesystem::file_size(checkpoint_path(), ec)) / 1e6;
      std::fprintf(stderr, "%s[%s] checkpoint at t = %.6g s (step %ld): %s, %.1f MB in %.2f s\n",
                   progress.clear_line(), st.name.c_str(), sim_.time(), sim_.steps(),
                   checkpoint_path().c_str(), ec ? 0.0 : mb,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count());
    }
    if (sig) {
      char what[128];
      std::snprintf(what, sizeof what, " at t = %.6g s (step %ld, stage %s): checkpoint ",
                    sim_.time(), sim_.steps(), st.name.c_str());
      throw Interrupted(sig, "stopped by " + signal_name(sig) + what + checkpoint_path());
    }
  }

  void write_checkpoint(const StageRun& run) {
    RunState s;
    s.stage = run.index;
    s.stage_t0 = run.t0;
    s.wall_start = run.wall_start;
    s.settle_energy = run.settle_energy;
    series_.save(s);
    profiles_.save(s);
    s.next_checkpoint = checkpoints_.next_time();
    s.next_frame = frames_->next_time();
    s.frame_index = frames_->frames();
    s.next_vtk = vtk_.next_time();
    s.vtk_times = vtk_.times();
    for (const auto& [k, v] : summary_entries_) {
      s.extra_keys.push_back(k);
      s.extra_values.push_back(v);
    }
    s.pack_path = pack_path_;
    s.particle_steps = particle_steps_;
    s.wall_seconds = wall_seconds();
    guard_.save(s);
    write_run_checkpoint(checkpoint_path(), header(false), &s,
                         [&](std::ostream& out) { sim_.write_checkpoint(out); });
  }

  //! With --resume: the header of the checkpoint this run continues from (checked against the
  //! scene), nullopt if there is none. That is checkpoint.bin; if it is damaged, with
  //! --from-previous checkpoint.bin.prev, without an error offering it (or saying there is no
  //! intact one). Nothing is changed in the folder.
  std::optional<CheckpointHeader> resume_header() {
    const std::string path = checkpoint_path(), prev = previous_checkpoint_path(path);
    resume_path_ = path;
    std::optional<CheckpointHeader> h;
    try {
      h = read_checkpoint_header(path);
    } catch (const DamagedCheckpoint& damaged) {
      std::optional<CheckpointHeader> ph;
      std::string why = "there is no " + prev;
      try {
        ph = read_checkpoint_header(prev);
        if (ph) {
          check_header(*ph);
          if (ph->finished)
            throw checkpoint::Error(prev + " is of a finished run");
        }
      } catch (const std::exception& e) {
        ph.reset();
        why = e.what();
      }
      if (!ph)
        throw DamagedCheckpoint(std::string(damaged.what()) + "; no intact previous checkpoint (" +
                                why + "): run without --resume to start again");
      if (!options_.from_previous) {
        char t[64];
        std::snprintf(t, sizeof t, "%.6g s (step %ld)", ph->time, ph->step);
        throw DamagedCheckpoint(std::string(damaged.what()) +
                                "; resume from the previous checkpoint at t = " + t +
                                ": --resume " + options_.out_dir + " --from-previous");
      }
      resume_path_ = prev;
      return ph;
    }
    if (h)
      check_header(*h);
    return h;
  }

  //! Loads this run's checkpoint; nullopt if there is none (the run starts from the beginning).
  //! Everything is read and checked (the checkpoint, series.csv, the .pvd files and their
  //! frames) before the first file of the folder is changed.
  std::optional<StageRun> resume(const std::vector<scene::Stage>& stages) {
    const auto h = resume_header();
    const std::string path = resume_path_;
    if (!h) {
      std::fprintf(stderr, "rolldem: no checkpoint %s: %s runs from the start\n", path.c_str(),
                   scene_.name.c_str());
      return std::nullopt;
    }
    if (h->finished)
      throw std::logic_error(path + ": resuming a finished run");
    CheckpointHeader stored;
    RunState s;
    read_run_checkpoint(path, stored, s, [&](std::istream& in) { sim_.read_checkpoint(in); });
    if (s.stage < 0 || static_cast<size_t>(s.stage) >= stages.size())
      throw checkpoint::Error(path + ": stage " + std::to_string(s.stage) + " does not exist");
    vtk_.check_resumable(sim_, s.vtk_times);
    profiles_.check_resumable(s, dir_ + "/profiles.csv"); // before series.csv is cut
    series_.restore(s, dir_ + "/series.csv");     // checks, then cuts the rows after the checkpoint
    profiles_.restore(s, dir_ + "/profiles.csv"); // likewise, with [profiles]
    if (path != checkpoint_path()) {
      // The damaged checkpoint is kept aside; the previous one, copied, is the current one now.
      const std::string cur = checkpoint_path();
      std::filesystem::rename(cur, cur + ".damaged");
      std::filesystem::copy_file(path, cur + ".tmp",
                                 std::filesystem::copy_options::overwrite_existing);
      std::filesystem::rename(cur + ".tmp", cur);
      std::fprintf(stderr, "rolldem: %s is damaged: kept as %s.damaged; resuming from %s\n",
                   cur.c_str(), cur.c_str(), path.c_str());
    }
    checkpoints_.restore(s.next_checkpoint);
    frames_->restore(s.next_frame, s.frame_index);
    vtk_.restore(sim_, s.next_vtk, s.vtk_times);
    summary_entries_.clear();
    for (size_t k = 0; k < s.extra_keys.size() && k < s.extra_values.size(); ++k)
      summary_entries_[s.extra_keys[k]] = s.extra_values[k];
    pack_path_ = s.pack_path;
    particle_steps_ = s.particle_steps;
    previous_wall_seconds_ = s.wall_seconds;
    guard_.restore(s, sim_.rayleigh_dt() / std::sqrt(stages[s.stage].modulus_scale),
                   stages[s.stage].name);
    std::fprintf(stderr,
                 "rolldem: resumed %s from %s at t = %.6g s (step %ld, stage %s); series.csv "
                 "continues after its row %ld\n",
                 scene_.name.c_str(), path.c_str(), sim_.time(), sim_.steps(),
                 stages[s.stage].name.c_str(), s.series_rows);
    if (sim_.restored_whole())
      std::fprintf(stderr,
                   "rolldem: note: the checkpoint holds the whole system (written on several "
                   "ranks, or read on several): the state continues exactly from it, the lists "
                   "built afresh, so sums over contacts come in another order and the run is "
                   "within round-off of an uninterrupted one, not bit for bit (docs/mpi.md)\n");
    else if (h->backend != options_.backend || h->threads != options_.threads)
      std::fprintf(stderr,
                   "rolldem: note: the checkpoint was written on %s with %d thread(s); positions "
                   "continue identically, sums over particles (kinetic energy, wall loads) may "
                   "differ in their last digits from an uninterrupted run\n",
                   h->backend.c_str(), h->threads);
    return StageRun{s.stage, s.stage_t0, s.wall_start, s.settle_energy};
  }

  // --- the run's end ----------------------------------------------------------------------

  RunSummary finish() {
    RunSummary out;
    out.wall_seconds = wall_seconds();
    out.steps = sim_.steps();
    const long particles = this->particles();
    const long particle_steps = link_ ? link_->sum_over_ranks(particle_steps_) : particle_steps_;
    if (link_)
      rank_report();
    out.particles = static_cast<int>(particles);
    out.dt = sim_.dt();
    out.ns_per_particle_step =
        particle_steps > 0 ? out.wall_seconds * 1e9 / static_cast<double>(particle_steps) : 0;
    out.peak_pressure = series_.peak_pressure();
    out.peak_displacement = series_.peak_displacement();
    write_summary(out);
    std::fprintf(stderr, "rolldem: %ld steps in %.1f s (%.1f ns per particle-step), wrote %s\n",
                 out.steps, out.wall_seconds, out.ns_per_particle_step, dir_.c_str());
    return out;
  }

  //! The whole system's particle count (a sum over the ranks on several: collective).
  int particles() const {
    return link_ ? static_cast<int>(link_->sum_over_ranks(static_cast<long>(sim_.n()))) : sim_.n();
  }

  //! Several ranks: the load of each at the last list build (owned particles, ghosts, pairs in
  //! contact), printed and kept for summary.json's "ranks"; and the grid.
  void rank_report() {
    const long contacts = count_contacts();
    const auto loads = link_->loads(contacts);
    std::ostringstream js;
    js << "[";
    for (std::size_t r = 0; r < loads.size(); ++r) {
      js << (r ? ",\n    " : "\n    ") << "{\"rank\": " << r << ", \"owned\": " << loads[r].owned
         << ", \"ghosts\": " << loads[r].ghosts << ", \"contacts\": " << loads[r].contacts << "}";
      std::fprintf(stderr, "rolldem: rank %zu: %ld particles, %ld ghosts, %ld contacts\n", r,
                   loads[r].owned, loads[r].ghosts, loads[r].contacts);
    }
    js << "\n  ]";
    summary_entries_["ranks"] = js.str();
    summary_entries_["ranks_grid"] = "[" + std::to_string(link_->decomposition().grid()[0]) + ", " +
                                     std::to_string(link_->decomposition().grid()[1]) + ", " +
                                     std::to_string(link_->decomposition().grid()[2]) + "]";
    summary_entries_["rebalances"] = std::to_string(link_->rebalances());
    if (link_->rebalances() > 0)
      std::fprintf(stderr, "rolldem: rebalanced %ld times\n", link_->rebalances());
  }

  //! This rank's pairs in contact now (a pair across ranks counts on both).
  long count_contacts() const {
    const auto snap = sim_.neighbors().cur;
    const auto state =
        Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim_.pair_state_rows());
    const auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), snap.offset);
    const auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), snap.count);
    const auto nb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), snap.neighbors);
    long contacts = 0;
    const int rows = static_cast<int>(cnt.extent(0));
    for (int i = 0; i < rows && i < static_cast<int>(state.extent(0)); ++i)
      for (int k = off(i); k < off(i) + cnt(i); ++k) {
        const int j = nb(k);
        double d2 = 0;
        for (int a = 0; a < 3; ++a) {
          const double d = state(j, a) - state(i, a);
          d2 += d * d;
        }
        const double rsum = state(i, pair_state::kRadius) + state(j, pair_state::kRadius);
        contacts += d2 < rsum * rsum;
      }
    return contacts;
  }

  void write_summary(const RunSummary& summary) const {
    std::ostringstream js;
    js << "{\n"
       << "  \"scene\": " << json_string(scene_.name) << ",\n"
       << "  \"steps\": " << summary.steps << ",\n"
       << "  \"particles\": " << summary.particles << ",\n"
       << "  \"dt\": " << num("%.17g", summary.dt) << ",\n"
       << "  \"rayleigh_time\": " << num("%.17g", sim_.rayleigh_dt()) << ",\n"
       << "  \"simulated_time\": " << num("%.17g", sim_.time()) << ",\n"
       << "  \"backend\": " << json_string(options_.backend) << ",\n"
       << "  \"threads\": " << options_.threads << ",\n"
       << "  \"kernel\": " << json_string(sim_.kernel_name()) << ",\n"
       << "  \"neighbor_builds\": " << sim_.neighbors().builds << ",\n";
    if (series_.moved_wall() >= 0)
      js << "  \"peak_pressure\": " << num("%.6g", summary.peak_pressure) << ",\n"
         << "  \"peak_displacement\": " << num("%.6g", summary.peak_displacement) << ",\n";
    for (const auto& [k, v] : summary_entries_)
      js << "  \"" << k << "\": " << v << ",\n";
    if (sizes_) // the [generate] cloud this run started from, against the requested sizes
      js << "  \"generated_sizes\": " << size_report_json(*sizes_) << ",\n";
    js << "  \"wall_seconds\": " << num("%.6f", summary.wall_seconds) << ",\n"
       << "  \"ns_per_particle_step\": " << num("%.3f", summary.ns_per_particle_step) << "\n"
       << "}\n";
    write_file_atomic(dir_ + "/summary.json", js.str());
  }

  const scene::Scene& scene_;
  std::string dir_;
  RunOptions options_;
  std::shared_ptr<parallel::SubDomainRun<ExecSpace, P>> link_; // several ranks only
  Simulation<ExecSpace, P> sim_;
  RunGuard<ExecSpace, P> guard_;
  SeriesOutput<ExecSpace, P> series_;
  ProfilesOutput<ExecSpace, P> profiles_; // profiles.csv, with [profiles]
  VtkOutput<decltype(sim_)> vtk_; // templated on the simulation type, whatever its parameters
  std::unique_ptr<FrameWriter<ExecSpace, P>> frames_;
  CheckpointPolicy checkpoints_;
  std::uint64_t fingerprint_;
  std::optional<scene::SizeReport> sizes_; // of the [generate] cloud, if the run starts from it
  std::string resume_path_;                // the checkpoint resume_header() chose
  std::map<std::string, std::string> summary_entries_; // extra summary.json entries
  std::string pack_path_;
  bool settled_ = false;             // the current stage ended settled
  double stage_seconds_ = 0;         // wall time of the current stage's loop (segment)
  long particle_steps_ = 0;          // over all segments of the run (resumes included)
  double previous_wall_seconds_ = 0; // wall time of the segments before the last resume
  std::chrono::steady_clock::time_point segment_start_;
};

} // namespace

// The "# recipe" of the pack at `path`, or "" if there is none (or no readable pack).
static std::string saved_pack_recipe(const std::string& path) {
  if (!std::filesystem::exists(path))
    return "";
  try {
    return scene::read_pack(path).recipe;
  } catch (const scene::SceneError&) {
    return ""; // a damaged pack is made again
  }
}

// Ensemble member k's own deposit (--ensemble-packs independent): the scene with its [generate]
// seed raised by k, so the packing stages deposit a different cloud. Only for scenes whose
// particles all come from [generate] (a file's particles would be the same in every member).
static scene::Scene member_deposit(const scene::Scene& scene, int k) {
  if (!scene.generate.enabled ||
      scene.particles.size() != static_cast<std::size_t>(scene.generate.count))
    throw scene::SceneError(scene.source +
                            ": --ensemble-packs independent needs a scene whose particles all "
                            "come from [generate] (member k deposits from its seed + k)");
  scene::Scene s = scene;
  s.generate.seed += static_cast<unsigned long long>(k);
  s.particles = scene::generate_particles(s.generate);
  s.name = scene.name + "/pack_" + std::to_string(k);
  return s;
}

// Where member k's own pack is made and saved: <out>/pack_<k>/.
static std::string member_pack_dir(const RunOptions& options, int k) {
  return options.out_dir + "/pack_" + std::to_string(k);
}

template <class ExecSpace, class P>
RunSummary run_scene_in(const scene::Scene& scene, const RunOptions& options) {
  const auto stages = effective_stages(scene);
  // One run of some stages in one folder; with --resume, a finished one is skipped and an
  // interrupted one continues from its checkpoint. `after` writes its extra outputs.
  auto run_in = [&](const scene::Scene& s, const std::string& dir,
                    const std::vector<scene::Stage>& list, auto after) {
    StageRunner<ExecSpace, P> runner(s, dir, options);
    if (runner.already_finished()) {
      std::fprintf(stderr, "rolldem: %s is complete in %s (its checkpoint says finished)\n",
                   s.name.c_str(), dir.c_str());
      return RunSummary{};
    }
    const RunSummary summary = runner.run(list);
    after(runner);
    runner.mark_finished();
    return summary;
  };
  const auto nothing = [](const StageRunner<ExecSpace, P>&) {};
  if (scene.variants.empty())
    return run_in(scene, options.out_dir, stages, [&](const StageRunner<ExecSpace, P>& runner) {
      write_stills(runner.simulation(), scene.render, options.out_dir, "",
                   options.draws); // [[render.stills]]
    });

  const int k = last_pack_stage(stages);
  if (k < 0)
    throw scene::SceneError(scene.source + ": [[variants]] need a stage with save_pack");
  const std::vector<scene::Stage> shared(stages.begin(), stages.begin() + k + 1);
  const std::vector<scene::Stage> rest(stages.begin() + k + 1, stages.end());
  RunSummary total;
  const std::string pack_path = options.out_dir + "/" + stages[k].save_pack;
  if (options.only_variant.empty()) {
    // A new run of the whole scene: no variant may later resume from an older run's state.
    if (!options.resume)
      for (const auto& v : scene.variants)
        remove_run_checkpoints(options.out_dir + "/" + v.name + "/checkpoint.bin");
    // A matching saved pack is reused. With --resume only if no checkpoint of the packing
    // stages is there to continue; without, the old one goes: it may be of another version of
    // the file, which a later --resume would refuse.
    const std::string recipe = pack_fingerprint(scene);
    const std::string shared_checkpoint = options.out_dir + "/checkpoint.bin";
    if (!options.repack && saved_pack_recipe(pack_path) == recipe &&
        !(options.resume && std::filesystem::exists(shared_checkpoint))) {
      remove_run_checkpoints(shared_checkpoint);
      std::fprintf(stderr,
                   "rolldem: reusing the pack %s: it was made from the same packing stages "
                   "(recipe %s); --repack makes it again\n",
                   pack_path.c_str(), recipe.c_str());
    } else {
      total = run_in(scene, options.out_dir, shared, nothing);
    }
  } else if (!std::filesystem::exists(pack_path)) {
    throw scene::SceneError("--variant " + options.only_variant + ": no saved pack " + pack_path +
                            " (run the scene once, e.g. with --shared-only, to make it)");
  }
  // Independent ensemble members: each its own deposit, made by the packing stages once (and
  // reused while its recipe matches), before any variant; --variant runs only read them, so
  // that variants run side by side share them.
  const bool independent = options.independent_packs && options.ensemble > 1;
  std::vector<std::string> member_packs(options.ensemble > 1 ? options.ensemble : 1, pack_path);
  for (int m = 1; independent && m < options.ensemble; ++m) {
    const scene::Scene sm = member_deposit(scene, m);
    const std::string dir = member_pack_dir(options, m);
    member_packs[m] = dir + "/" + stages[k].save_pack;
    const bool matches = saved_pack_recipe(member_packs[m]) == pack_fingerprint(sm);
    if (!options.only_variant.empty()) {
      if (!matches)
        throw scene::SceneError(
            "--variant " + options.only_variant + ": no pack of ensemble member " +
            std::to_string(m) + " in " + dir + " (make them first: --shared-only --ensemble " +
            std::to_string(options.ensemble) + " --ensemble-packs independent)");
      continue;
    }
    if (matches && !options.repack) {
      std::fprintf(stderr, "rolldem: reusing ensemble member %d's pack %s\n", m,
                   member_packs[m].c_str());
      continue;
    }
    if (!options.resume)
      remove_run_checkpoints(dir + "/checkpoint.bin");
    const RunSummary s = run_in(sm, dir, shared, nothing);
    total.steps += s.steps;
    total.wall_seconds += s.wall_seconds;
  }
  if (options.shared_only)
    return total;
  const scene::Pack pack = scene::read_pack(pack_path);
  bool found = false;
  for (const auto& v : scene.variants) {
    if (!options.only_variant.empty() && v.name != options.only_variant)
      continue;
    found = true;
    scene::Scene sv = with_overrides(scene, v.materials);
    sv.particles = pack.particles;
    sv.name = scene.name + "/" + v.name;
    const std::string dir = options.out_dir + "/" + v.name;
    const RunSummary s = run_in(sv, dir, rest, [&](const StageRunner<ExecSpace, P>& runner) {
      // The final state, for `rolldem render` (e.g. with --reference the shared pack).
      runner.write_state(dir + "/final.csv");
      write_stills(runner.simulation(), scene.render, options.out_dir, v.name,
                   options.draws); // [[render.stills]]
    });
    total.steps += s.steps;
    total.wall_seconds += s.wall_seconds;
    // The ensemble's other members: the same push from jittered copies of the pack, or from
    // the members' own deposits.
    std::vector<std::string> member_dirs = {dir};
    for (int k = 1; k < options.ensemble; ++k) {
      scene::Scene sk = sv;
      sk.particles = independent ? scene::read_pack(member_packs[k]).particles
                                 : scene::jittered(pack.particles, options.jitter,
                                                   static_cast<std::uint64_t>(k),
                                                   sv.simulation.max_overlap_fraction);
      sk.name = sv.name + "/member_" + std::to_string(k);
      member_dirs.push_back(dir + "/member_" + std::to_string(k));
      const RunSummary m = run_in(sk, member_dirs.back(), rest, nothing);
      total.steps += m.steps;
      total.wall_seconds += m.wall_seconds;
    }
    if (options.ensemble > 1)
      write_ensemble_outputs(sv, rest, v.name, member_dirs, options.jitter, independent, dir);
  }
  if (!found)
    throw scene::SceneError("--variant " + options.only_variant +
                            ": the scene has no such variant");
  return total;
}

// The scene's precision picks the Simulation instantiation, once, here.
template <class ExecSpace>
RunSummary run_scene(const scene::Scene& scene, const RunOptions& options) {
  if (!precision_built(scene.simulation.precision))
    throw scene::SceneError(scene.source + ": precision \"" +
                            precision_name(scene.simulation.precision) +
                            "\" is not built into this rolldem (CMake ROLLDEM_PRECISIONS)");
  return with_precision(scene.simulation.precision, [&](auto precision) {
    return run_scene_in<ExecSpace, decltype(precision)>(scene, options);
  });
}

template RunSummary run_scene<Kokkos::Serial>(const scene::Scene&, const RunOptions&);
#ifdef KOKKOS_ENABLE_OPENMP
template RunSummary run_scene<Kokkos::OpenMP>(const scene::Scene&, const RunOptions&);
#endif
#ifdef KOKKOS_ENABLE_CUDA
template RunSummary run_scene<Kokkos::Cuda>(const scene::Scene&, const RunOptions&);
#endif

} // namespace rolldem
