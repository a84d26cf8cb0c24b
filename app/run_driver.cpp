#include "run_driver.hpp"

#include "atomic_file.hpp"
#include "frame_writer.hpp"
#include "interrupt.hpp"
#include "kernels/checkpoint.hpp"
#include "kernels/simulation.hpp"
#include "kernels/watchdog.hpp"
#include "profiling_region.hpp"
#include "run_checkpoint.hpp"
#include "scene/pack_io.hpp"
#include "series_writer.hpp"
#include "stage_control.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <unistd.h>

namespace rolldem {
namespace {

// Reads one particle's field for a probe column (one element copied, any memory space).
template <class View>
double element(const View& v, int i, int d) {
  auto one = Kokkos::subview(v, i, d);
  auto h = Kokkos::create_mirror_view(one);
  Kokkos::deep_copy(h, one);
  return h();
}

struct ProbeColumn {
  std::string particle_name;
  char quantity;  // 'x' position, 'v' velocity, 'w' angular velocity, 'f' force
  int component;
};

// A JSON string literal (names come from scene files and may hold quotes or backslashes).
std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string num(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

const char* until_name(scene::Stage::Until u) {
  switch (u) {
  case scene::Stage::Until::Settled: return "settled";
  case scene::Stage::Until::WallDisplacement: return "wall_displacement";
  default: return "time";
  }
}

// Bulk properties of the current pack, for the inertial number and the Rankine reference.
struct PackStats {
  int particles = 0;
  double mass = 0, height = 0, width = 0, bulk_density = 0, mean_diameter = 0, sum_m_d = 0;
};

PackStats pack_stats(const std::vector<scene::Particle>& ps, const scene::Scene& scene) {
  PackStats s;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const auto& p : ps) {
    const auto& m = scene.materials[scene.material_index(p.material)];
    const double mass = m.density * 4.0 / 3.0 * M_PI * p.radius * p.radius * p.radius;
    s.mass += mass;
    s.sum_m_d += mass * 2 * p.radius;
    s.mean_diameter += 2 * p.radius;
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], p.position[d] - p.radius);
      hi[d] = std::max(hi[d], p.position[d] + p.radius);
    }
  }
  s.particles = static_cast<int>(ps.size());
  if (s.particles > 0) {
    s.mean_diameter /= s.particles;
    s.height = hi[2];
    s.width = hi[1] - lo[1];
    s.bulk_density = s.mass / ((hi[0] - lo[0]) * (hi[1] - lo[1]) * std::max(hi[2], 1e-300));
  }
  return s;
}

template <class ExecSpace>
class StageRunner {
public:
  StageRunner(const scene::Scene& scene, const std::string& dir, const RunOptions& options)
      : scene_(scene), dir_(dir), options_(options), sim_(scene), watchdog_(sim_),
        fingerprint_(run_fingerprint(options.scene_hash, scene)) {
    std::filesystem::create_directories(dir_);
    start_points_.resize(scene.walls.size());
    for (size_t w = 0; w < scene.walls.size(); ++w) start_points_[w] = sim_.walls().w[w].point;
    columns_ = {"t", "stage", "kinetic_energy"};
    for (const auto& w : scene.walls)
      for (const char* q : {"fx", "fy", "fz", "hc", "contacts", "disp", "P"})
        columns_.push_back(w.name + "." + q);
    for (const auto& pr : scene.probes)
      for (const auto& f : pr.fields) {
        columns_.push_back(pr.name + "." + f);
        probes_.push_back({pr.particle, f.size() == 1 ? 'x' : f[0], f.back() - 'x'});
      }
    // Fitted to the initial state, also when resuming: a resumed run draws the same frames.
    frames_ = std::make_unique<FrameWriter<ExecSpace>>(sim_, dir_);
  }

  const Simulation<ExecSpace>& simulation() const { return sim_; }
  std::string checkpoint_path() const { return dir_ + "/checkpoint.bin"; }

  // With --resume: true if this run's checkpoint says it finished (its outputs are complete).
  bool already_finished() const {
    if (!options_.resume) return false;
    const auto h = read_checkpoint_header(checkpoint_path());
    if (!h) return false;
    check_header(*h);
    return h->finished;
  }

  RunSummary run(const std::vector<scene::Stage>& stages) {
    if (const int sig = pending_interrupt())
      throw Interrupted(sig, "stopped by " + signal_name(sig) + " before " + dir_ +
                                 " started (nothing to keep there)");
    std::optional<StageRun> resumed;
    if (options_.resume) resumed = resume(stages);
    if (!resumed) {
      std::filesystem::remove(checkpoint_path());  // a stale one must not be resumed later
      series_ = std::make_unique<SeriesWriter>(dir_ + "/series.csv", columns_);
      next_checkpoint_ = sim_.time() + scene_.output.checkpoint_every;
    }
    std::fprintf(stderr, "rolldem: scene %s -> %s: %d particles, backend %s, %d thread(s)\n",
                 scene_.name.c_str(), dir_.c_str(), sim_.n(), options_.backend.c_str(),
                 options_.threads);
    segment_start_ = last_checkpoint_wall_ = std::chrono::steady_clock::now();
    const size_t first = resumed ? static_cast<size_t>(resumed->index) : 0;
    for (size_t k = first; k < stages.size(); ++k) {
      const ProfilingRegion region("rolldem::stage " + stages[k].name);
      const StageRun run = resumed && k == first ? *resumed : begin_stage(stages[k], static_cast<int>(k));
      continue_stage(stages[k], run);
    }
    Kokkos::fence();
    summary_.wall_seconds = wall_seconds();
    summary_.steps = sim_.steps();
    summary_.particles = sim_.n();
    summary_.dt = sim_.dt();
    summary_.ns_per_particle_step =
        particle_steps_ > 0 ? summary_.wall_seconds * 1e9 / static_cast<double>(particle_steps_) : 0;
    write_summary();
    std::fprintf(stderr, "rolldem: %ld steps in %.1f s (%.1f ns per particle-step), wrote %s\n",
                 summary_.steps, summary_.wall_seconds, summary_.ns_per_particle_step, dir_.c_str());
    return summary_;
  }

  // Once every output of this run is written: --resume then skips it.
  void mark_finished() {
    write_run_checkpoint(checkpoint_path(), header(true), nullptr, {});
  }

private:
  // What the step loop of a stage needs besides the simulation (saved in checkpoints).
  struct StageRun {
    int index;
    double t0;            // simulated time at the stage's start
    Vec3 wall_start;      // the moved wall's point then
    double settle_energy;  // "settled" threshold [J]
  };

  int moved_wall_index(const scene::Stage& st) const {
    for (size_t w = 0; w < scene_.walls.size(); ++w)
      if (!st.move_wall.empty() && scene_.walls[w].name == st.move_wall) return static_cast<int>(w);
    return -1;
  }

  // The stage's set-up, and its first row and frame.
  StageRun begin_stage(const scene::Stage& st, int index) {
    if (st.remove_above) {
      const int removed = sim_.remove_above(*st.remove_above);
      std::fprintf(stderr, "[%s] removed %d particles with z > %g m, %d remain\n", st.name.c_str(),
                   removed, *st.remove_above, sim_.n());
      extra_["removed_particles"] = num("%.0f", removed);
    }
    if (st.reset_reference) sim_.reset_reference();
    sim_.set_contact_table(stage_contact_table(scene_, st));
    sim_.set_dt(stage_dt(scene_, st));
    sim_.set_damping_rate(st.damping_rate);
    sim_.set_skin_fraction(st.skin_fraction ? *st.skin_fraction : scene_.simulation.skin_fraction);
    // New physics: a new energy baseline (the state itself passed the previous stage's last
    // check, or the scene's validation).
    watch_stage(st);
    const double g = std::sqrt(scene_.simulation.gravity[0] * scene_.simulation.gravity[0] +
                               scene_.simulation.gravity[1] * scene_.simulation.gravity[1] +
                               scene_.simulation.gravity[2] * scene_.simulation.gravity[2]);
    const PackStats stats = pack_stats(sim_.snapshot(), scene_);
    const double settle_energy = st.settle_ratio * stats.sum_m_d * (g > 0 ? g : 1.0);

    const int wall = moved_wall_index(st);
    const Vec3 velocity{st.wall_velocity[0], st.wall_velocity[1], st.wall_velocity[2]};
    const double speed = norm(velocity);
    const Vec3 wall_start = wall >= 0 ? sim_.walls().w[wall].point : Vec3{0, 0, 0};

    std::fprintf(stderr, "[%s] stage %d: until %s, dt = %.4g s, kernel %s\n", st.name.c_str(),
                 index, until_name(st.until), sim_.dt(), sim_.kernel_name().c_str());
    if (wall >= 0 && speed > 0) {
      // Inertial number I = gamma_dot d / sqrt(p / rho_s): shear rate V / h, p = rho_bulk g h / 2.
      const auto& m = scene_.materials[scene_.material_index(scene_.particles[0].material)];
      const double p = stats.bulk_density * g * stats.height / 2;
      const double inertial = speed / stats.height * stats.mean_diameter / std::sqrt(p / m.density);
      std::fprintf(stderr, "[%s] wall %s at %.4g m/s (ramp %.3g s): inertial number I = %.2e\n",
                   st.name.c_str(), st.move_wall.c_str(), speed, st.ramp_time, inertial);
      extra_["inertial_number"] = num("%.4e", inertial);
      moved_wall_ = wall;
      peak_pressure_ = 0;
    }
    if (next_output_ < 0) next_output_ = sim_.time();  // first row at the start
    if (sim_.time() >= next_output_ - 1e-12) write_row(index);  // row at the stage's start
    if (frames_->due(sim_.time())) frames_->write(sim_);
    return {index, sim_.time(), wall_start, settle_energy};
  }

  // The stage's steps from the current state (its start, or a checkpoint), then its end.
  void continue_stage(const scene::Stage& st, const StageRun& run) {
    const int wall = moved_wall_index(st);
    const Vec3 velocity{st.wall_velocity[0], st.wall_velocity[1], st.wall_velocity[2]};
    const double speed = norm(velocity);
    const double end_time = run.t0 + st.duration;
    const long steps0 = sim_.steps();
    const auto c0 = std::chrono::steady_clock::now();
    auto last_progress = c0;
    const bool tty = isatty(STDERR_FILENO);
    bool done = false, settled = false;
    double displacement = 0;
    while (!done) {
      const double ts = sim_.time() - run.t0;
      if (wall >= 0) sim_.set_wall_velocity(wall, ramp_factor(ts + 0.5 * sim_.dt(), st.ramp_time) * velocity);
      // Decide before stepping whether this step ends the stage, so that it records loads.
      bool last = sim_.time() + sim_.dt() >= end_time - 1e-12;
      if (st.until == scene::Stage::Until::WallDisplacement && wall >= 0) {
        const auto& w = sim_.walls().w[wall];
        last |= norm(w.point + sim_.dt() * w.velocity - run.wall_start) >= st.distance;
      }
      const bool out = last || sim_.time() + sim_.dt() >= next_output_ - 1e-12;
      sim_.step(out);
      particle_steps_ += sim_.n();
      if (wall >= 0) displacement = norm(sim_.walls().w[wall].point - run.wall_start);
      done = last;
      const bool frame = frames_->due(sim_.time()) || (last && frames_->enabled());
      // Always before anything is written, and every kWatchdogEvery steps.
      if (out || frame || sim_.steps() % kWatchdogEvery == 0) guard();
      if (frame) frames_->write(sim_);
      if (out) {
        const double ke = write_row(run.index);
        if (st.until == scene::Stage::Until::Settled && ke < run.settle_energy) settled = done = true;
      }
      // A stage's last step is never checkpointed: a signal then stops the next stage after its
      // first step (or, after the last stage, lets the run finish).
      if (!done) checkpoint_if_due(st, run, tty);
      if (options_.progress) {
        const auto now = std::chrono::steady_clock::now();
        if (std::chrono::duration<double>(now - last_progress).count() > 2.0) {
          last_progress = now;
          const double el = std::chrono::duration<double>(now - c0).count();
          const double rate = (sim_.steps() - steps0) / el;
          double remaining = (end_time - sim_.time()) / sim_.dt() / rate;
          if (st.until == scene::Stage::Until::WallDisplacement && speed > 0)
            remaining = std::min(remaining, (st.distance - displacement) / speed / sim_.dt() / rate);
          std::fprintf(stderr, "%s[%s] t = %.4f s, %.0f steps/s, %.0f ns/particle-step, ETA %s%.0f s%s",
                       tty ? "\r" : "", st.name.c_str(), sim_.time(), rate,
                       1e9 / (rate * sim_.n()), st.until == scene::Stage::Until::Settled ? "<= " : "",
                       remaining, tty ? "   " : "\n");
        }
      }
    }
    if (options_.progress && tty) std::fprintf(stderr, "\n");
    if (wall >= 0) sim_.set_wall_velocity(wall, {0, 0, 0});
    if (st.until == scene::Stage::Until::Settled)
      std::fprintf(stderr, "[%s] %s at t = %.4f s (kinetic energy %.3e J, threshold %.3e J)\n",
                   st.name.c_str(), settled ? "settled" : "WARNING: not settled within duration",
                   sim_.time(), sim_.kinetic_energy(), run.settle_energy);
    if (options_.watchdog) {
      // Its cost, as a share of this (part of the) stage's wall time: informative, not saved.
      const double stage_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
      std::fprintf(stderr,
                   "[%s] watchdog: %ld checks, deepest overlap %.3g of the smaller radius (limit %.3g); "
                   "checks took %.3g s, %.2f%% of the stage's %.3g s\n",
                   st.name.c_str(), stage_checks_, stage_max_overlap_,
                   watchdog_.settings().max_overlap_fraction, watch_seconds_,
                   stage_seconds > 0 ? 100 * watch_seconds_ / stage_seconds : 0.0, stage_seconds);
      max_overlap_ = std::max(max_overlap_, stage_max_overlap_);
      extra_["watchdog_checks"] = num("%.0f", static_cast<double>(checks_));
      extra_["max_overlap_fraction"] = num("%.6g", max_overlap_);
    }
    if (!st.save_pack.empty()) save_pack(st);
  }

  double wall_seconds() const {
    return previous_wall_seconds_ +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - segment_start_).count();
  }

  // --- checkpoints ------------------------------------------------------------------------

  CheckpointHeader header(bool finished) const {
    return {scene_.name, fingerprint_, finished, options_.backend, options_.threads};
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

  // A checkpoint after this step if one is due: every checkpoint_every simulated seconds,
  // every checkpoint_wall_seconds of wall time, and on SIGINT/SIGTERM, which then stops the run.
  void checkpoint_if_due(const scene::Stage& st, const StageRun& run, bool tty) {
    const int sig = pending_interrupt();
    const auto& out = scene_.output;
    const bool by_time = out.checkpoint_every > 0 && sim_.time() >= next_checkpoint_ - 1e-12;
    const bool by_wall =
        out.checkpoint_wall_seconds > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint_wall_).count() >=
            out.checkpoint_wall_seconds;
    if (!sig && !by_time && !by_wall) return;
    if (by_time)
      next_checkpoint_ = std::max(next_checkpoint_ + out.checkpoint_every, sim_.time() + 0.5 * sim_.dt());
    guard(true);  // no checkpoint of a state the watchdog rejects
    const auto c0 = std::chrono::steady_clock::now();
    write_checkpoint(run);
    last_checkpoint_wall_ = std::chrono::steady_clock::now();
    if (options_.progress || sig) {
      std::error_code ec;
      const double mb = static_cast<double>(std::filesystem::file_size(checkpoint_path(), ec)) / 1e6;
      std::fprintf(stderr, "%s[%s] checkpoint at t = %.6g s (step %ld): %s, %.1f MB in %.2f s\n",
                   tty && options_.progress ? "\r\033[K" : "", st.name.c_str(), sim_.time(),
                   sim_.steps(), checkpoint_path().c_str(), ec ? 0.0 : mb,
                   std::chrono::duration<double>(last_checkpoint_wall_ - c0).count());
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
    s.next_output = next_output_;
    s.next_checkpoint = next_checkpoint_;
    s.next_frame = frames_->next_time();
    s.frame_index = frames_->frames();
    s.moved_wall = moved_wall_;
    s.peak_pressure = peak_pressure_;
    s.summary_peak_pressure = summary_.peak_pressure;
    s.summary_peak_displacement = summary_.peak_displacement;
    for (const auto& [k, v] : extra_) {
      s.extra_keys.push_back(k);
      s.extra_values.push_back(v);
    }
    s.pack_path = pack_path_;
    s.series_bytes = series_->bytes();
    s.series_rows = series_->rows();
    s.particle_steps = particle_steps_;
    s.wall_seconds = wall_seconds();
    s.watchdog_checks = checks_;
    s.stage_watchdog_checks = stage_checks_;
    s.max_overlap = max_overlap_;
    s.stage_max_overlap = stage_max_overlap_;
    write_run_checkpoint(checkpoint_path(), header(false), &s,
                         [&](std::ostream& out) { sim_.write_checkpoint(out); });
  }

  // Loads this run's checkpoint; nullopt if there is none (the run starts from the beginning).
  std::optional<StageRun> resume(const std::vector<scene::Stage>& stages) {
    const std::string path = checkpoint_path();
    const auto h = read_checkpoint_header(path);
    if (!h) {
      std::fprintf(stderr, "rolldem: no checkpoint %s: %s runs from the start\n", path.c_str(),
                   scene_.name.c_str());
      return std::nullopt;
    }
    check_header(*h);
    if (h->finished) throw std::logic_error(path + ": resuming a finished run");
    CheckpointHeader stored;
    RunState s;
    read_run_checkpoint(path, stored, s, [&](std::istream& in) { sim_.read_checkpoint(in); });
    if (s.stage < 0 || static_cast<size_t>(s.stage) >= stages.size())
      throw checkpoint::Error(path + ": stage " + std::to_string(s.stage) + " does not exist");
    next_output_ = s.next_output;
    next_checkpoint_ = s.next_checkpoint;
    frames_->restore(s.next_frame, s.frame_index);
    moved_wall_ = s.moved_wall;
    peak_pressure_ = s.peak_pressure;
    summary_.peak_pressure = s.summary_peak_pressure;
    summary_.peak_displacement = s.summary_peak_displacement;
    extra_.clear();
    for (size_t k = 0; k < s.extra_keys.size() && k < s.extra_values.size(); ++k)
      extra_[s.extra_keys[k]] = s.extra_values[k];
    pack_path_ = s.pack_path;
    particle_steps_ = s.particle_steps;
    previous_wall_seconds_ = s.wall_seconds;
    // The watchdog starts a new energy baseline; its first check is the uninterrupted run's next.
    watchdog_.rebase(sim_.rayleigh_dt() / std::sqrt(stages[s.stage].modulus_scale), stages[s.stage].name);
    checks_ = s.watchdog_checks;
    stage_checks_ = s.stage_watchdog_checks;
    max_overlap_ = s.max_overlap;
    stage_max_overlap_ = s.stage_max_overlap;
    series_ = std::make_unique<SeriesWriter>(dir_ + "/series.csv", columns_, s.series_bytes,
                                             s.series_rows);
    std::fprintf(stderr,
                 "rolldem: resumed %s from %s at t = %.6g s (step %ld, stage %s); series.csv "
                 "continues after its row %ld\n",
                 scene_.name.c_str(), path.c_str(), sim_.time(), sim_.steps(),
                 stages[s.stage].name.c_str(), s.series_rows);
    if (h->backend != options_.backend || h->threads != options_.threads)
      std::fprintf(stderr,
                   "rolldem: note: the checkpoint was written on %s with %d thread(s); positions "
                   "continue identically, sums over particles (kinetic energy, wall loads) may "
                   "differ in their last digits from an uninterrupted run\n",
                   h->backend.c_str(), h->threads);
    return StageRun{s.stage, s.stage_t0, s.wall_start, s.settle_energy};
  }

  // A new energy baseline and fresh per-stage counters: the physics (contact table, moduli, dt,
  // particles) may change between stages.
  void watch_stage(const scene::Stage& st) {
    watchdog_.rebase(sim_.rayleigh_dt() / std::sqrt(st.modulus_scale), st.name);
    stage_checks_ = 0;
    stage_max_overlap_ = 0;
    watch_seconds_ = 0;
  }

  // Runs the watchdog; on a failure saves the last good state and throws WatchdogError. A
  // `peek` (before a checkpoint, whose timing may depend on the wall clock) neither counts nor
  // moves the energy baseline, so that the counters and the checks of a resumed run are those
  // of an uninterrupted one.
  void guard(bool peek = false) {
    if (!options_.watchdog) return;
    const auto t0 = std::chrono::steady_clock::now();
    auto failure = watchdog_.check(sim_, !peek);
    watch_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!failure) {
      if (!peek) {
        ++stage_checks_;
        ++checks_;
        stage_max_overlap_ = std::max(stage_max_overlap_, watchdog_.last_scan().overlap);
      }
      return;
    }
    std::string msg = failure->message;
    if (watchdog_.has_good_state()) {
      const std::string path = dir_ + "/failure_state.csv";
      scene::write_pack(path, watchdog_.failure_state(sim_));
      msg += " The state at the last good check (step " + std::to_string(watchdog_.good_step()) +
             ", t = " + num("%.6g", watchdog_.good_time()) + " s) is saved in " + path +
             " (a pack file: `rolldem render` draws it, [pack] file = ... loads it).";
    } else {
      msg += " No check of this run had passed yet; nothing was saved.";
    }
    throw WatchdogError(msg);
  }

  double write_row(int stage) {
    const ProfilingRegion region("rolldem::output_row");
    const double ke = sim_.kinetic_energy();
    std::vector<double> row = {sim_.time(), static_cast<double>(stage), ke};
    const auto loads = sim_.wall_loads();
    for (size_t w = 0; w < loads.size(); ++w) {
      const auto& l = loads[w];
      const Vec3 n = sim_.walls().w[w].normal;
      const double disp = dot(sim_.walls().w[w].point - start_points_[w], n);
      const double pressure = wall_pressure(l, n);
      row.insert(row.end(), {l.force.x, l.force.y, l.force.z, l.max_contact_z,
                             static_cast<double>(l.contacts), disp, pressure});
      if (static_cast<int>(w) == moved_wall_ && pressure > peak_pressure_) {
        peak_pressure_ = pressure;
        summary_.peak_pressure = pressure;
        summary_.peak_displacement = disp;
      }
    }
    for (const auto& pc : probes_) {
      const int i = index_of(pc.particle_name);
      const auto& p = sim_.particles();
      switch (pc.quantity) {
      case 'v': row.push_back(element(p.v, i, pc.component)); break;
      case 'w': row.push_back(element(p.omega, i, pc.component)); break;
      case 'f': row.push_back(element(p.force, i, pc.component)); break;
      default: row.push_back(element(p.x, i, pc.component)); break;
      }
    }
    series_->write_row(row);
    next_output_ = std::max(next_output_ + scene_.output.every, sim_.time() + 0.5 * sim_.dt());
    return ke;
  }

  // Current index of a named particle (indices change when particles are removed or sorted).
  int index_of(const std::string& name) {
    if (sim_.layout_version() != cached_layout_) {
      names_.clear();
      const auto index = sim_.index_of_ids();
      for (size_t id = 0; id < index.size(); ++id)
        if (index[id] >= 0 && !scene_.particles[id].name.empty()) names_[scene_.particles[id].name] = index[id];
      cached_layout_ = sim_.layout_version();
    }
    auto it = names_.find(name);
    if (it == names_.end()) throw std::runtime_error("probe particle \"" + name + "\" was removed");
    return it->second;
  }

public:
  // The current state as a pack file (particles and the walls' current points).
  void write_state(const std::string& path) const {
    scene::Pack pack;
    pack.scene_name = scene_.name;
    pack.time = sim_.time();
    pack.particles = sim_.snapshot();
    for (size_t w = 0; w < scene_.walls.size(); ++w) {
      const Vec3 p = sim_.walls().w[w].point;
      pack.walls.push_back({scene_.walls[w].name, {p.x, p.y, p.z}});
    }
    scene::write_pack(path, pack);
  }

private:
  void save_pack(const scene::Stage& st) {
    const ProfilingRegion region("rolldem::save_pack");
    const std::string path = dir_ + "/" + st.save_pack;
    write_state(path);
    scene::Pack pack;
    pack.particles = sim_.snapshot();
    const PackStats s = pack_stats(pack.particles, scene_);
    pack_path_ = path;
    extra_["pack_particles"] = num("%.0f", s.particles);
    extra_["pack_mass_kg"] = num("%.6g", s.mass);
    extra_["pack_height_m"] = num("%.6g", s.height);
    extra_["pack_bulk_density"] = num("%.6g", s.bulk_density);
    // Rankine passive reference, eq. (2), for the particles' friction angle, and the same force
    // expressed in eq. (6) units for a box of this width: P6 = (1/2 rho g H^2 Kp) * width / H.
    const auto& m = scene_.materials[scene_.material_index(pack.particles.front().material)];
    const double g = std::fabs(scene_.simulation.gravity[2]);
    const double kp = std::pow(std::tan(M_PI / 4 + m.friction_angle_deg * M_PI / 360), 2);
    const double rankine = 0.5 * s.bulk_density * g * s.height * s.height * kp;
    extra_["rankine_friction_angle_deg"] = num("%.6g", m.friction_angle_deg);
    extra_["rankine_passive_N_per_m_width"] = num("%.6g", rankine);
    extra_["rankine_passive_eq6"] = num("%.6g", rankine * s.width / s.height);
    extra_["pack_width_m"] = num("%.6g", s.width);
    std::fprintf(stderr,
                 "[%s] saved pack %s: %d particles, mass %.4f kg, height %.4f m, bulk density "
                 "%.1f kg/m^3; Rankine passive (phi = %.0f deg): %.3f N per m of wall width = %.3f N/m "
                 "in eq. (6) units for this %.4f m wide box\n",
                 st.name.c_str(), path.c_str(), s.particles, s.mass, s.height, s.bulk_density,
                 m.friction_angle_deg, rankine, rankine * s.width / s.height, s.width);
  }

  void write_summary() {
    std::ostringstream js;
    js << "{\n"
       << "  \"scene\": " << json_string(scene_.name) << ",\n"
       << "  \"steps\": " << summary_.steps << ",\n"
       << "  \"particles\": " << summary_.particles << ",\n"
       << "  \"dt\": " << num("%.17g", summary_.dt) << ",\n"
       << "  \"rayleigh_time\": " << num("%.17g", sim_.rayleigh_dt()) << ",\n"
       << "  \"simulated_time\": " << num("%.17g", sim_.time()) << ",\n"
       << "  \"backend\": " << json_string(options_.backend) << ",\n"
       << "  \"threads\": " << options_.threads << ",\n"
       << "  \"kernel\": " << json_string(sim_.kernel_name()) << ",\n"
       << "  \"neighbor_builds\": " << sim_.neighbors().builds << ",\n";
    if (moved_wall_ >= 0)
      js << "  \"peak_pressure\": " << num("%.6g", summary_.peak_pressure) << ",\n"
         << "  \"peak_displacement\": " << num("%.6g", summary_.peak_displacement) << ",\n";
    for (const auto& [k, v] : extra_) js << "  \"" << k << "\": " << v << ",\n";
    js << "  \"wall_seconds\": " << num("%.6f", summary_.wall_seconds) << ",\n"
       << "  \"ns_per_particle_step\": " << num("%.3f", summary_.ns_per_particle_step) << "\n"
       << "}\n";
    write_file_atomic(dir_ + "/summary.json", js.str());
  }

  const scene::Scene& scene_;
  std::string dir_;
  RunOptions options_;
  Simulation<ExecSpace> sim_;
  Watchdog<ExecSpace> watchdog_;
  std::unique_ptr<SeriesWriter> series_;
  std::unique_ptr<FrameWriter<ExecSpace>> frames_;
  std::vector<ProbeColumn> probes_;
  std::vector<Vec3> start_points_;
  std::map<std::string, int> names_;
  long cached_layout_ = -1;
  double next_output_ = -1;
  int moved_wall_ = -1;
  double peak_pressure_ = 0;
  long checks_ = 0, stage_checks_ = 0;              // watchdog checks in the run, in the stage
  double watch_seconds_ = 0;                        // wall time of this stage's checks
  double stage_max_overlap_ = 0, max_overlap_ = 0;  // deepest overlap fraction seen by checks
  std::string pack_path_;
  std::map<std::string, std::string> extra_;
  RunSummary summary_;
  std::uint64_t fingerprint_;
  std::vector<std::string> columns_;
  double next_checkpoint_ = 0;
  long particle_steps_ = 0;            // over all segments of the run (resumes included)
  double previous_wall_seconds_ = 0;   // wall time of the segments before the last resume
  std::chrono::steady_clock::time_point segment_start_, last_checkpoint_wall_;
};

}  // namespace

template <class ExecSpace>
RunSummary run_scene(const scene::Scene& scene, const RunOptions& options) {
  const auto stages = effective_stages(scene);
  // One run of some stages in one folder; with --resume, a finished one is skipped and an
  // interrupted one continues from its checkpoint. `after` writes its extra outputs.
  auto run_in = [&](const scene::Scene& s, const std::string& dir,
                    const std::vector<scene::Stage>& list, auto after) {
    StageRunner<ExecSpace> runner(s, dir, options);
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
  const auto nothing = [](const StageRunner<ExecSpace>&) {};
  if (scene.variants.empty())
    return run_in(scene, options.out_dir, stages, [&](const StageRunner<ExecSpace>& runner) {
      write_stills(runner.simulation(), options.out_dir, "");  // [[render.stills]]
    });

  const int k = last_pack_stage(stages);
  if (k < 0) throw scene::SceneError(scene.source + ": [[variants]] need a stage with save_pack");
  const std::vector<scene::Stage> shared(stages.begin(), stages.begin() + k + 1);
  const std::vector<scene::Stage> rest(stages.begin() + k + 1, stages.end());
  RunSummary total;
  const std::string pack_path = options.out_dir + "/" + stages[k].save_pack;
  if (options.only_variant.empty()) {
    // A new run of the whole scene: no variant may later resume from an older run's state.
    if (!options.resume)
      for (const auto& v : scene.variants)
        std::filesystem::remove(options.out_dir + "/" + v.name + "/checkpoint.bin");
    total = run_in(scene, options.out_dir, shared, nothing);
  } else if (!std::filesystem::exists(pack_path)) {
    throw scene::SceneError("--variant " + options.only_variant + ": no saved pack " + pack_path +
                            " (run the scene once, e.g. with --shared-only, to make it)");
  }
  if (options.shared_only) return total;
  const scene::Pack pack = scene::read_pack(pack_path);
  bool found = false;
  for (const auto& v : scene.variants) {
    if (!options.only_variant.empty() && v.name != options.only_variant) continue;
    found = true;
    scene::Scene sv = with_overrides(scene, v.materials);
    sv.particles = pack.particles;
    sv.name = scene.name + "/" + v.name;
    const std::string dir = options.out_dir + "/" + v.name;
    const RunSummary s = run_in(sv, dir, rest, [&](const StageRunner<ExecSpace>& runner) {
      // The final state, for `rolldem render` (e.g. with --reference the shared pack).
      runner.write_state(dir + "/final.csv");
      write_stills(runner.simulation(), options.out_dir, v.name);  // [[render.stills]]
    });
    total.steps += s.steps;
    total.wall_seconds += s.wall_seconds;
  }
  if (!found) throw scene::SceneError("--variant " + options.only_variant + ": the scene has no such variant");
  return total;
}

template RunSummary run_scene<Kokkos::Serial>(const scene::Scene&, const RunOptions&);
#ifdef KOKKOS_ENABLE_OPENMP
template RunSummary run_scene<Kokkos::OpenMP>(const scene::Scene&, const RunOptions&);
#endif

}  // namespace rolldem
