#include "render/walls.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace rolldem::render {

std::vector<Eigen::Vector3d> clip_plane_to_box(const std::array<double, 3>& point,
                                               const std::array<double, 3>& normal,
                                               const std::array<double, 3>& lo,
                                               const std::array<double, 3>& hi) {
  std::vector<Eigen::Vector3d> out;
  Eigen::Vector3d n(normal[0], normal[1], normal[2]);
  if (!(n.norm() > 0))
    return out;
  n.normalize();
  const Eigen::Vector3d p(point[0], point[1], point[2]);
  Eigen::Vector3d c[8];
  double d[8];
  const Eigen::Vector3d a(lo[0], lo[1], lo[2]), b(hi[0], hi[1], hi[2]);
  const double eps = 1e-9 * std::max((b - a).norm(), 1e-300);
  for (int k = 0; k < 8; ++k) {
    c[k] = {(k & 1) ? b.x() : a.x(), (k & 2) ? b.y() : a.y(), (k & 4) ? b.z() : a.z()};
    d[k] = n.dot(c[k] - p);
    if (std::abs(d[k]) <= eps) {
      d[k] = 0;
      out.push_back(c[k]);
    }
  }
  for (int k = 0; k < 8; ++k)
    for (int bit = 1; bit < 8; bit <<= 1) {
      const int j = k | bit;
      if (j == k)
        continue;
      if ((d[k] < 0 && d[j] > 0) || (d[k] > 0 && d[j] < 0))
        out.push_back(c[k] + (d[k] / (d[k] - d[j])) * (c[j] - c[k]));
    }
  // Drop duplicates (a plane through a corner reaches it from several edges).
  std::vector<Eigen::Vector3d> unique;
  for (const auto& q : out)
    if (std::none_of(unique.begin(), unique.end(),
                     [&](const Eigen::Vector3d& u) { return (u - q).norm() <= 10 * eps; }))
      unique.push_back(q);
  if (unique.size() < 3)
    return unique;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  for (const auto& q : unique)
    center += q;
  center /= static_cast<double>(unique.size());
  const Eigen::Vector3d u = n.unitOrthogonal(), w = n.cross(u);
  std::sort(unique.begin(), unique.end(), [&](const Eigen::Vector3d& q, const Eigen::Vector3d& r) {
    return std::atan2((q - center).dot(w), (q - center).dot(u)) <
           std::atan2((r - center).dot(w), (r - center).dot(u));
  });
  return unique;
}

} // namespace rolldem::render
