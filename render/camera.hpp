// A camera fitted to an axis-aligned box: orthographic (default) or perspective, any view
// direction. OpenGL conventions: view space looks along -z, clip space is [-1, 1]^3.
#pragma once
#include "render/render_settings.hpp"

#include <Eigen/Core>
#include <array>
#include <optional>

namespace rolldem::render {

struct CameraSettings {
  Projection projection = Projection::Orthographic;
  std::array<double, 3> view_direction{0, 1, 0}; // the camera looks along this
  std::array<double, 3> up{0, 0, 1};             // screen-up hint (orthogonalised)
  std::optional<std::array<double, 3>> target;   // look-at point; empty = box centre
  double fov_deg = 30;                           // vertical field of view, perspective only
  double margin = 0.05;                          // fraction of the box added on each side
};

class Camera {
public:
  // Fits the view to the box [lo, hi] grown by margin * (hi - lo) on each side, centred on the
  // target. width > 0 px; height 0 = from the fitted view's aspect ratio, otherwise the view is
  // widened in one direction to fill width x height. Throws RenderError on bad settings.
  static Camera fit(const CameraSettings& settings, const std::array<double, 3>& lo,
                    const std::array<double, 3>& hi, int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  Projection projection_kind() const { return kind_; }
  const Eigen::Matrix4d& view() const { return view_; }
  const Eigen::Matrix4d& projection() const { return proj_; }
  Eigen::Matrix4d view_projection() const { return proj_ * view_; }
  const Eigen::Vector3d& eye() const { return eye_; }
  const Eigen::Vector3d& forward() const { return forward_; }
  const Eigen::Vector3d& right() const { return right_; }
  const Eigen::Vector3d& up() const { return up_; }

  // Image coordinates of a world point: x to the right, y down, origin at the top-left corner of
  // the image (pixel (i, j) covers [i, i+1) x [j, j+1), so its centre is at (i + 0.5, j + 0.5)).
  Eigen::Vector2d world_to_pixel(const Eigen::Vector3d& p) const;
  // Pixels per metre in the image plane: exact for orthographic views; for perspective, at the
  // depth of the target.
  double pixels_per_metre() const { return px_per_m_; }

private:
  Projection kind_ = Projection::Orthographic;
  int width_ = 0, height_ = 0;
  Eigen::Matrix4d view_ = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d proj_ = Eigen::Matrix4d::Identity();
  Eigen::Vector3d eye_{0, 0, 0}, forward_{0, 1, 0}, right_{1, 0, 0}, up_{0, 0, 1};
  double px_per_m_ = 1;
};

} // namespace rolldem::render
