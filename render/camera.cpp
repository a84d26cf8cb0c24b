#include "render/camera.hpp"

#include "render/render_error.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

namespace rolldem::render {

namespace {
constexpr double kPi = 3.14159265358979323846;
Eigen::Vector3d vec(const std::array<double, 3>& a) {
  return {a[0], a[1], a[2]};
}
} // namespace

Camera Camera::fit(const CameraSettings& s, const std::array<double, 3>& lo_in,
                   const std::array<double, 3>& hi_in, int width, int height) {
  if (width <= 0 || height < 0)
    throw RenderError("render: image size " + std::to_string(width) + " x " +
                      std::to_string(height) + " is invalid (width > 0, height >= 0)");
  if (!(s.margin >= 0))
    throw RenderError("render: margin must be >= 0");
  const Eigen::Vector3d lo0 = vec(lo_in).cwiseMin(vec(hi_in));
  const Eigen::Vector3d hi0 = vec(lo_in).cwiseMax(vec(hi_in));
  const Eigen::Vector3d size = hi0 - lo0;
  const Eigen::Vector3d lo = lo0 - s.margin * size, hi = hi0 + s.margin * size;
  if (!((hi - lo).maxCoeff() > 0))
    throw RenderError("render: the fitted box is empty");

  Camera c;
  c.kind_ = s.projection;
  const Eigen::Vector3d dir = vec(s.view_direction);
  if (!(dir.norm() > 0))
    throw RenderError("render: view_direction must be non-zero");
  c.forward_ = dir.normalized();
  Eigen::Vector3d r = c.forward_.cross(vec(s.up));
  if (!(r.norm() > 1e-9 * vec(s.up).norm()) || !(r.norm() > 0))
    throw RenderError("render: up must not be parallel to view_direction");
  c.right_ = r.normalized();
  c.up_ = c.right_.cross(c.forward_);
  const Eigen::Vector3d target = s.target ? vec(*s.target) : Eigen::Vector3d(0.5 * (lo + hi));

  // Box corners in camera axes, relative to the target.
  double hw = 0, hh = 0, fmin = 0, fmax = 0, reach = 0;
  Eigen::Vector3d corners[8];
  for (int k = 0; k < 8; ++k) {
    corners[k] = {(k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z()};
    const Eigen::Vector3d d = corners[k] - target;
    hw = std::max(hw, std::abs(d.dot(c.right_)));
    hh = std::max(hh, std::abs(d.dot(c.up_)));
    fmin = std::min(fmin, d.dot(c.forward_));
    fmax = std::max(fmax, d.dot(c.forward_));
    reach = std::max(reach, d.norm());
  }
  // A box seen exactly edge-on in one direction still needs a visible extent.
  const double tiny = 1e-6 * reach;
  hw = std::max(hw, tiny);
  hh = std::max(hh, tiny);

  c.width_ = width;
  if (height == 0) {
    c.height_ = std::max(1, static_cast<int>(std::lround(width * hh / hw)));
  } else {
    c.height_ = height;
  }
  const double aspect = static_cast<double>(c.width_) / c.height_;
  if (hw / hh > aspect)
    hh = hw / aspect;
  else
    hw = hh * aspect;

  double near_d, far_d, dist;
  c.proj_.setZero();
  if (s.projection == Projection::Orthographic) {
    dist = 2 * reach + fmax; // eye well outside the box
    near_d = std::max(1e-9, dist + fmin - 0.5 * reach);
    far_d = dist + fmax + 0.5 * reach;
    c.proj_(0, 0) = 1 / hw;
    c.proj_(1, 1) = 1 / hh;
    c.proj_(2, 2) = -2 / (far_d - near_d);
    c.proj_(2, 3) = -(far_d + near_d) / (far_d - near_d);
    c.proj_(3, 3) = 1;
    c.px_per_m_ = c.width_ / (2 * hw);
  } else {
    if (!(s.fov_deg > 0 && s.fov_deg < 179))
      throw RenderError("render: fov_deg must be in (0, 179)");
    const double ty = std::tan(0.5 * s.fov_deg * kPi / 180), tx = ty * aspect;
    dist = 0;
    for (const auto& p : corners) {
      const Eigen::Vector3d d = p - target;
      const double a_f = d.dot(c.forward_);
      dist = std::max(dist, std::abs(d.dot(c.right_)) / tx - a_f);
      dist = std::max(dist, std::abs(d.dot(c.up_)) / ty - a_f);
      dist = std::max(dist, -a_f + 1e-3 * reach);
    }
    near_d = std::max(1e-6 * reach, 0.5 * (dist + fmin));
    far_d = 1.5 * (dist + fmax) + 1e-6 * reach;
    c.proj_(0, 0) = 1 / tx;
    c.proj_(1, 1) = 1 / ty;
    c.proj_(2, 2) = -(far_d + near_d) / (far_d - near_d);
    c.proj_(2, 3) = -2 * far_d * near_d / (far_d - near_d);
    c.proj_(3, 2) = -1;
    c.px_per_m_ = c.height_ / (2 * ty * dist);
  }
  c.eye_ = target - dist * c.forward_;

  c.view_.setIdentity();
  c.view_.block<1, 3>(0, 0) = c.right_.transpose();
  c.view_.block<1, 3>(1, 0) = c.up_.transpose();
  c.view_.block<1, 3>(2, 0) = -c.forward_.transpose();
  c.view_.block<3, 1>(0, 3) = -(c.view_.block<3, 3>(0, 0) * c.eye_);
  return c;
}

Eigen::Vector2d Camera::world_to_pixel(const Eigen::Vector3d& p) const {
  const Eigen::Vector4d clip = proj_ * view_ * p.homogeneous();
  const double nx = clip.x() / clip.w(), ny = clip.y() / clip.w();
  return {(0.5 * nx + 0.5) * width_, (0.5 - 0.5 * ny) * height_};
}

} // namespace rolldem::render
