// rolldem's off-screen renderer: particles drawn straight from the engine's Kokkos Views into an
// RGBA image (OSMesa, no X server), written as PNG. See docs/render.md.
//
//   rolldem::render::Renderer r(settings, box_lo, box_hi, walls);  // RenderSettings, WallPlanes
//   const auto& image = r.render_frame(particles, time); // any DeviceType
//   rolldem::render::write_png("frame_0001.png", image);
#pragma once
#include "kernels/particles.hpp"
#include "render/camera.hpp"
#include "render/field.hpp"
#include "render/field_kernel.hpp"
#include "render/gl_draw.hpp"
#include "render/image.hpp"
#include "render/png_io.hpp"
#include "render/render_error.hpp"
#include "render/render_settings.hpp"
#include "render/text.hpp"

#include <Kokkos_Core.hpp>
#include <array>
#include <chrono>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace rolldem::render {

// Knobs that are not part of the scene file (tests, benchmarks).
struct RenderOptions {
  bool legend = true; // colour bar + time band under the particle view
  int gl_major = 3;   // OpenGL version requested from OSMesa (core, then compat)
  int gl_minor = 3;
  SphereMethod spheres = SphereMethod::Impostor;
  int supersample = 1; // 2..4: draw at n x n the resolution and average (antialiasing, ~n^2 cost)
  std::string font_path = default_font_path();
};

// Wall-clock split of the last render_frame [ms].
struct FrameTimings {
  double field_ms = 0;    // field kernel + range reduction + host mirrors
  double draw_ms = 0;     // buffer upload + GL draw (to glFinish)
  double draw_cpu_ms = 0; // the same, as CPU time of all the process's threads (llvmpipe's)
  double readback_ms = 0; // glReadPixels + colour bar and text
};

namespace detail {
struct ScratchBase {
  virtual ~ScratchBase() = default;
};
template <class DeviceType>
struct Scratch : ScratchBase {
  FieldView<DeviceType> value;
};
} // namespace detail

// One OSMesa context per Renderer, made current on the calling thread at each frame. A Renderer
// that has drawn a frame holds a Kokkos View (the field values): destroy it before
// Kokkos::finalize().
class Renderer {
public:
  // The view is fitted to the box [lo, hi] (see Camera::fit); walls are clipped to it.
  // Throws RenderError for a bad size, range or camera, or when no OpenGL context can be created.
  Renderer(const RenderSettings& settings, const std::array<double, 3>& lo,
           const std::array<double, 3>& hi, const std::vector<WallPlane>& walls = {},
           const RenderOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Walls move during a run: call with their current points (and normals) before a frame.
  void set_walls(const std::vector<WallPlane>& walls);
  // Fixed colour range [lo, hi] in SI units of the field, or empty = automatic per frame.
  void set_range(const std::optional<std::array<double, 2>>& range);

  // Draws particles 0 .. p.n-1 at simulated time `time` [s]. The image is the renderer's own,
  // valid until its next frame (copy it to keep it). Displacements are of the unwrapped
  // positions along the periodic axes of `box` (a periodic scene's Simulation::periodic_box()).
  template <class DeviceType, class P>
  const Image& render_frame(const ParticleViews<DeviceType, P>& p, double time,
                            const PeriodicBox& box = PeriodicBox());

  // The same from arrays already in host memory (strides as in SphereArrays, values in SI).
  const Image& render_host_arrays(const SphereArrays& spheres, double time);

  int width() const;       // image size [px]
  int height() const;      // = view height + legend band
  int view_height() const; // rows 0 .. view_height()-1 show the particles
  const Camera& camera() const;
  const FieldInfo& field() const;
  const ColorTable& colors() const;
  std::array<double, 2> last_range() const; // colour range of the last frame [SI]
  const FrameTimings& last_timings() const;
  const std::string& gl_description() const; // the OSMesa context's GL version and renderer

private:
  // The host half of a frame (GL, text); the value range [vmin, vmax] is over particles.
  const Image& draw(const SphereArrays& spheres, float vmin, float vmax, double time,
                    double field_ms);

  int layers() const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<detail::ScratchBase> scratch_; // the reused device View<float*> of values
};

template <class DeviceType, class P>
const Image& Renderer::render_frame(const ParticleViews<DeviceType, P>& p, double time,
                                    const PeriodicBox& box) {
  const auto t0 = std::chrono::steady_clock::now();
  const int n = p.n;
  if (n < 0 ||
      (n > 0 && (static_cast<int>(p.x.extent(0)) < n || static_cast<int>(p.radius.extent(0)) < n)))
    throw RenderError("render: ParticleViews holds fewer entries than its count n");

  auto* scratch = dynamic_cast<detail::Scratch<DeviceType>*>(scratch_.get());
  if (!scratch) {
    scratch_ = std::make_unique<detail::Scratch<DeviceType>>();
    scratch = static_cast<detail::Scratch<DeviceType>*>(scratch_.get());
  }
  if (static_cast<int>(scratch->value.extent(0)) < n)
    scratch->value = FieldView<DeviceType>(
        Kokkos::view_alloc(Kokkos::WithoutInitializing, "rolldem::render::value"), n);

  float vmin = 0, vmax = 0;
  if (n > 0) {
    compute_field(p, field().field, layers(), scratch->value, box);
    const auto r = field_range(scratch->value, n);
    vmin = r.min_val;
    vmax = r.max_val;
  }
  Kokkos::fence();

  // Host access: on host backends these are the very same Views (no copy); on devices, one copy
  // of what is drawn.
  const auto hx = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.x);
  const auto hr = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.radius);
  const auto hv = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), scratch->value);
  using x_layout = typename std::decay_t<decltype(hx)>::array_layout;
  static_assert(std::is_same<x_layout, Kokkos::LayoutRight>::value ||
                    std::is_same<x_layout, Kokkos::LayoutLeft>::value,
                "render_frame: positions must be a LayoutRight or LayoutLeft N x 3 View");
  SphereArrays s;
  s.n = n;
  s.value = hv.data();
  std::vector<double> x_double, r_double; // float precision only: the drawer reads doubles
  if constexpr (std::is_same_v<typename P::state, double>) {
    s.x = hx.data();
    // LayoutRight: xyz of a particle adjacent (strides 3, 1); LayoutLeft: one column each.
    s.x_stride_i = static_cast<std::ptrdiff_t>(hx.stride(0));
    s.x_stride_k = static_cast<std::ptrdiff_t>(hx.stride(1));
    s.radius = hr.data();
  } else {
    x_double.resize(3 * static_cast<size_t>(n));
    r_double.resize(n);
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k)
        x_double[3 * i + k] = hx(i, k);
      r_double[i] = hr(i);
    }
    s.x = x_double.data();
    s.x_stride_i = 3;
    s.x_stride_k = 1;
    s.radius = r_double.data();
  }
  const double field_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return draw(s, vmin, vmax, time, field_ms);
}

} // namespace rolldem::render
