#include "pareto_front.hpp"

#include <algorithm>
#include <cmath>

namespace rolldem::validation {

std::vector<bool> pareto_front(const std::vector<FrontPoint>& points, double noise_floor,
                               double time_tolerance) {
  auto judged = [&](double e) { return std::max(e, noise_floor); };
  std::vector<bool> on(points.size(), false);
  for (size_t a = 0; a < points.size(); ++a) {
    const double ta = points[a].seconds, ea = judged(points[a].error);
    if (!std::isfinite(ea) || !std::isfinite(ta))
      continue;
    bool dominated = false;
    for (size_t b = 0; b < points.size() && !dominated; ++b) {
      const double tb = points[b].seconds, eb = judged(points[b].error);
      if (b == a || !std::isfinite(eb) || !std::isfinite(tb))
        continue;
      dominated = tb <= ta * (1 + time_tolerance) && eb <= ea * (1 + kErrorTolerance) &&
                  (tb < ta * (1 - time_tolerance) || eb < ea * (1 - kErrorTolerance));
    }
    on[a] = !dominated;
  }
  return on;
}

} // namespace rolldem::validation
