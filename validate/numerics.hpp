// The numerical settings a validation case runs with: what `rolldem bench error-vs-time` varies
// and `rolldem validate` keeps at the scene defaults. They change speed and accuracy, never the
// physics the case models (material, geometry, loading).
#pragma once
#include "scene/scene.hpp"

#include <chrono>

namespace rolldem::validation {

struct Numerics {
  double dt_fraction = scene::Simulation{}.dt_rayleigh_fraction; //!< dt / Rayleigh time
  double skin_fraction = scene::Simulation{}.skin_fraction;      //!< skin / min radius
  Precision precision = scene::Simulation{}.precision;           //!< kernels/precision.hpp
};

//! Applies the numerics to a scene built by a case.
inline void apply(const Numerics& n, scene::Scene& s) {
  s.simulation.dt_rayleigh_fraction = n.dt_fraction;
  s.simulation.dt.reset();
  s.simulation.skin_fraction = n.skin_fraction;
  s.simulation.precision = n.precision;
}

//! Wall-clock seconds of what a case times: its steps, not its set-up or its checks' output.
class Stopwatch {
public:
  void start() { t0_ = std::chrono::steady_clock::now(); }
  void stop() {
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  double seconds() const { return seconds_; }

private:
  std::chrono::steady_clock::time_point t0_;
  double seconds_ = 0;
};

} // namespace rolldem::validation
