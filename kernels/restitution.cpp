#include "restitution.hpp"

#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

namespace rolldem {
namespace {

struct CollisionResult {
  double restitution;
  double duration;
};

// Integrates the dimensionless damped Hertz collision until the clamped force vanishes.
CollisionResult simulate_collision(double gamma_n) {
  const double c = gamma_n * std::sqrt(1.5);
  auto accel = [c](double x, double v) {
    if (x <= 0)
      return 0.0;
    const double q = std::sqrt(std::sqrt(x)); // x^{1/4}
    const double f = x * q * q + c * q * v;
    return f > 0 ? -f : 0.0;
  };
  const double h = 1e-4; // RK4 error at this step is below 1e-9 in e (checked against h/4)
  double x = 0, v = 1, t = 0;
  bool compressed = false;
  for (int step = 0; step < 10000000; ++step) {
    const double k1x = v, k1v = accel(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (vn < 0)
      compressed = true;
    // Contact ends when the (clamped) force is zero on the way out, or the overlap closes.
    if (compressed && (xn <= 0 || accel(xn, vn) == 0.0)) {
      // Linear interpolation of the end time inside the last step is not needed for e:
      // after the force vanishes the relative speed is constant.
      return {-vn, t + h};
    }
    x = xn;
    v = vn;
    t += h;
  }
  throw std::runtime_error("restitution calibration did not converge");
}

} // namespace

double restitution_for_damping(double gamma_n) {
  return simulate_collision(gamma_n).restitution;
}

double contact_duration_dimensionless(double gamma_n) {
  return simulate_collision(gamma_n).duration;
}

double damping_for_restitution(double e) {
  if (!(e > 0 && e <= 1))
    throw std::invalid_argument("restitution must be in (0, 1]");
  if (e == 1)
    return 0;
  static std::mutex mutex;
  static std::map<double, double> cache;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(e); it != cache.end())
    return it->second;
  double lo = 0, hi = 1;
  while (restitution_for_damping(hi) > e)
    hi *= 2; // e(gamma) decreases monotonically
  for (int it = 0; it < 60 && hi - lo > 1e-10; ++it) {
    const double mid = 0.5 * (lo + hi);
    (restitution_for_damping(mid) > e ? lo : hi) = mid;
  }
  const double gamma = 0.5 * (lo + hi);
  cache[e] = gamma;
  return gamma;
}

} // namespace rolldem
