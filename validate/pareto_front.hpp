// The run-time-against-error front of one case: a point is on it when no other point is both
// no slower and no less accurate, and strictly better in one of the two. Errors at or below a
// noise floor (the spread a chaotic case shows between equally good runs) cannot be told apart:
// they count as equal to the floor, so among them only the fastest can be on the front. Run
// times are measured, so they are noisy: times within a relative `time_tolerance` of each other
// count as equal (a rerun of the same setting differs by a few per cent here). Errors within a
// relative kErrorTolerance of each other count as equal too: a 1e-4 relative difference in an
// error (float rounding, say) is not an accuracy a user can choose by.
#pragma once
#include <vector>

namespace rolldem::validation {

struct FrontPoint {
  double seconds = 0;
  double error = 0; //!< not finite: a failed run, never on the front
};

inline constexpr double kTimeTolerance = 0.05;
inline constexpr double kErrorTolerance = 0.01;

//! on_front[k] for every point; noise_floor = 0 means none. Point b dominates a when
//! t_b <= t_a (1 + tol) and e_b <= e_a (1 + etol), and t_b < t_a (1 - tol) or
//! e_b < e_a (1 - etol) (errors judged as max(e, noise_floor); etol = kErrorTolerance).
std::vector<bool> pareto_front(const std::vector<FrontPoint>& points, double noise_floor = 0,
                               double time_tolerance = kTimeTolerance);

} // namespace rolldem::validation
