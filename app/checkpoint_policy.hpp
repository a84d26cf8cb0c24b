//! When a run writes a checkpoint: every `every` s of simulated time (0 = never), every
//! `wall_seconds` of wall-clock time (0 = never), and when SIGINT/SIGTERM arrived.
#pragma once
#include <algorithm>
#include <chrono>

namespace rolldem {

class CheckpointPolicy {
public:
  CheckpointPolicy(double every, double wall_seconds)
      : every_(every), wall_seconds_(wall_seconds) {}

  //! The first periodic checkpoint comes `every` after `time` (a new run's start).
  void start(double time) { next_ = time + every_; }
  //! Wall-clock periods count from now (a run or a resumed segment starts).
  void start_clock() { last_write_ = std::chrono::steady_clock::now(); }

  //! Whether a checkpoint is due after the step that ended at `time`; a periodic one moves the
  //! next time on (by `every`, or past `time` if steps are longer).
  bool due(double time, double dt, bool signalled) {
    const bool by_time = every_ > 0 && time >= next_ - 1e-12;
    const bool by_wall =
        wall_seconds_ > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_write_).count() >=
            wall_seconds_;
    if (by_time)
      next_ = std::max(next_ + every_, time + 0.5 * dt);
    return signalled || by_time || by_wall;
  }
  //! A checkpoint was written now.
  void written() { last_write_ = std::chrono::steady_clock::now(); }

  double next_time() const { return next_; }
  void restore(double next_time) { next_ = next_time; }

private:
  double every_, wall_seconds_;
  double next_ = 0;
  std::chrono::steady_clock::time_point last_write_;
};

} // namespace rolldem
