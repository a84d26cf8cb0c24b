// The OpenGL part of a frame: spheres (impostors or instanced meshes) and wall outlines drawn
// into the current GlContext's framebuffer, then read back into an Image.
#pragma once
#include "render/camera.hpp"
#include "render/colormap.hpp"
#include "render/image.hpp"

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rolldem::render {

enum class SphereMethod {
  Impostor,      // a point per sphere, made a screen-aligned quad by a geometry shader and
                 // ray-cast in the fragment shader: exact silhouette, normal and depth (default)
  ImpostorQuads, // the same quad from instancing (4 vertices per instance), for comparison
  Mesh,          // an instanced 320-triangle icosphere per sphere, for comparison
};

// One frame's particle arrays in host memory, exactly as GL reads them (no copies are made):
// centre component k of particle i is x[i * x_stride_i + k * x_stride_k] (in doubles), so an
// interleaved LayoutRight N x 3 View has strides (3, 1) and a LayoutLeft one (1, extent).
struct SphereArrays {
  int n = 0;
  const double* x = nullptr;
  std::ptrdiff_t x_stride_i = 3, x_stride_k = 1;
  const double* radius = nullptr; // contiguous, n entries
  const float* value = nullptr;   // contiguous, n entries: the field value (SI units)
};

struct WallOutline {
  std::vector<Eigen::Vector3d> polygon; // clip_plane_to_box
};

class GlDrawer {
public:
  // Needs the GlContext current. Compiles the shaders (throws RenderError with the log).
  GlDrawer(SphereMethod method, const ColorTable& table);
  ~GlDrawer();
  GlDrawer(const GlDrawer&) = delete;
  GlDrawer& operator=(const GlDrawer&) = delete;

  // Clears to background and draws; [lo, hi] normalises continuous tables. Returns after glFinish.
  void draw(const SphereArrays& spheres, const Camera& camera, float lo, float hi,
            const std::array<double, 3>& background, const std::vector<WallOutline>& walls,
            float wall_line_px);
  // Reads the width x height framebuffer into rgba (top row first, 4 bytes per pixel).
  void read_pixels(std::uint8_t* rgba, int width, int height);

private:
  SphereMethod method_;
  bool continuous_;
  int table_size_;
  unsigned sphere_program_ = 0, wall_program_ = 0;
  unsigned vao_ = 0, wall_vao_ = 0;
  unsigned x_buffer_ = 0, radius_buffer_ = 0, value_buffer_ = 0, mesh_buffer_ = 0,
           mesh_index_buffer_ = 0, wall_buffer_ = 0, table_texture_ = 0;
  int mesh_index_count_ = 0;
};

} // namespace rolldem::render
