//! The progress line of a stage: simulated time, steps per second, ns per particle-step and
//! the time left, at most every 2 s; one updating line on a terminal, else one line each.
#pragma once
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace rolldem {

class ProgressMeter {
public:
  ProgressMeter(const std::string& stage, long steps, bool enabled)
      : stage_(stage), steps0_(steps), enabled_(enabled), tty_(isatty(STDERR_FILENO)),
        start_(std::chrono::steady_clock::now()), last_(start_) {}

  //! steps_left: at the current rate, until the stage's end time; wall_steps_left (< 0: none):
  //! until its wall has travelled its distance. `upper_bound`: the stage may end earlier
  //! (settled), so the time shown is a bound.
  void update(double time, long steps, int particles, double steps_left, double wall_steps_left,
              bool upper_bound) {
    if (!enabled_)
      return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_).count() <= 2.0)
      return;
    last_ = now;
    const double rate = (steps - steps0_) / seconds();
    double remaining = steps_left / rate;
    if (wall_steps_left >= 0)
      remaining = std::min(remaining, wall_steps_left / rate);
    std::fprintf(stderr, "%s[%s] t = %.4f s, %.0f steps/s, %.0f ns/particle-step, ETA %s%.0f s%s",
                 tty_ ? "\r" : "", stage_.c_str(), time, rate, 1e9 / (rate * particles),
                 upper_bound ? "<= " : "", remaining, tty_ ? "   " : "\n");
  }
  //! Ends the updating line.
  void finish() const {
    if (enabled_ && tty_)
      std::fprintf(stderr, "\n");
  }
  //! Wall time since the stage (segment) started [s].
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  //! A message printed between progress lines clears the current one first.
  const char* clear_line() const { return enabled_ && tty_ ? "\r\033[K" : ""; }

private:
  std::string stage_;
  long steps0_;
  bool enabled_, tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

} // namespace rolldem
