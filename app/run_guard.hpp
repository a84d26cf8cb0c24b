//! The run-time watchdog as a run uses it: checks with counters for summary.json and the stage
//! report, and on a failure the last good state saved as DIR/failure_state.csv and a
//! WatchdogError (exit status 3).
#pragma once
#include "app/run_checkpoint.hpp"
#include "app/run_driver.hpp"
#include "app/run_report.hpp"
#include "kernels/watchdog.hpp"
#include "scene/pack_io.hpp"
#include "setup/state_pack.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>

namespace rolldem {

template <class ExecSpace, class P = DoublePrecision>
class RunGuard {
public:
  RunGuard(const Simulation<ExecSpace, P>& sim, const scene::Scene& scene, const std::string& dir,
           bool enabled)
      : scene_(scene), dir_(dir), enabled_(enabled), watchdog_(sim) {}

  //! A new energy baseline and fresh per-stage counters: the physics (contact table, moduli,
  //! dt, particles) may change between stages. rayleigh_time: at the stage's moduli.
  void begin_stage(double rayleigh_time, const std::string& stage) {
    watchdog_.rebase(rayleigh_time, stage);
    stage_checks_ = 0;
    stage_max_overlap_ = 0;
    seconds_ = 0;
  }

  //! Checks the current state; on a failure saves the last good state and throws
  //! WatchdogError. A `peek` (before a checkpoint, whose timing may depend on the wall clock)
  //! neither counts nor moves the energy baseline, so that the counters and the checks of a
  //! resumed run are those of an uninterrupted one.
  void check(const Simulation<ExecSpace, P>& sim, bool peek = false) {
    if (!enabled_)
      return;
    const auto t0 = std::chrono::steady_clock::now();
    auto failure = watchdog_.check(sim, !peek);
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
      scene::write_pack(path, failure_pack(watchdog_.failure_state(), scene_));
      msg += " The state at the last good check (step " + std::to_string(watchdog_.good_step()) +
             ", t = " + num("%.6g", watchdog_.good_time()) + " s) is saved in " + path +
             " (a pack file: `rolldem render` draws it, [pack] file = ... loads it).";
    } else {
      msg += " No check of this run had passed yet; nothing was saved.";
    }
    throw WatchdogError(msg);
  }

  //! The stage's report line (the checks' cost as a share of its wall time: informative, not
  //! saved) and the run's summary.json entries.
  void end_stage(const std::string& stage, double stage_seconds,
                 std::map<std::string, std::string>& summary) {
    if (!enabled_)
      return;
    std::fprintf(
        stderr,
        "[%s] watchdog: %ld checks, deepest overlap %.3g of the smaller radius (limit %.3g); "
        "checks took %.3g s, %.2f%% of the stage's %.3g s\n",
        stage.c_str(), stage_checks_, stage_max_overlap_, watchdog_.settings().max_overlap_fraction,
        seconds_, stage_seconds > 0 ? 100 * seconds_ / stage_seconds : 0.0, stage_seconds);
    max_overlap_ = std::max(max_overlap_, stage_max_overlap_);
    summary["watchdog_checks"] = num("%.0f", static_cast<double>(checks_));
    summary["max_overlap_fraction"] = num("%.6g", max_overlap_);
  }

  void save(RunState& s) const {
    s.watchdog_checks = checks_;
    s.stage_watchdog_checks = stage_checks_;
    s.max_overlap = max_overlap_;
    s.stage_max_overlap = stage_max_overlap_;
  }
  //! After a resume the watchdog starts a new energy baseline; its first check is the
  //! uninterrupted run's next.
  void restore(const RunState& s, double rayleigh_time, const std::string& stage) {
    watchdog_.rebase(rayleigh_time, stage);
    checks_ = s.watchdog_checks;
    stage_checks_ = s.stage_watchdog_checks;
    max_overlap_ = s.max_overlap;
    stage_max_overlap_ = s.stage_max_overlap;
  }

private:
  const scene::Scene& scene_;
  std::string dir_;
  bool enabled_;
  Watchdog<ExecSpace, P> watchdog_;
  long checks_ = 0, stage_checks_ = 0;             // checks in the run, in the stage
  double seconds_ = 0;                             // wall time of this stage's checks
  double stage_max_overlap_ = 0, max_overlap_ = 0; // deepest overlap fraction seen by checks
};

} // namespace rolldem
