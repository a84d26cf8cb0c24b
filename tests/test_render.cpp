// Off-screen renderer: small known scenes rendered through OSMesa and checked pixel by pixel.
#include "backends.hpp"
#include "kernels/particles.hpp"
#include "render/camera.hpp"
#include "render/colormap.hpp"
#include "render/field_kernel.hpp"
#include "render/legend.hpp"
#include "render/png_io.hpp"
#include "render/renderer.hpp"
#include "render/walls.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

using namespace rolldem;
using render::Image;
using render::Renderer;

struct Ball {
  std::array<double, 3> x;
  double r;
  std::array<double, 3> u{0, 0, 0}; // displacement x - x_ref
  int material = 0;
  std::array<double, 3> v{0, 0, 0};
  std::array<double, 3> w{0, 0, 0};
};

template <class Space>
ParticleViews<Space> make_particles(const std::vector<Ball>& balls) {
  ParticleViews<Space> p(static_cast<int>(balls.size()));
  auto x = Kokkos::create_mirror_view(p.x);
  auto x_ref = Kokkos::create_mirror_view(p.x_ref);
  auto v = Kokkos::create_mirror_view(p.v);
  auto w = Kokkos::create_mirror_view(p.omega);
  auto r = Kokkos::create_mirror_view(p.radius);
  auto m = Kokkos::create_mirror_view(p.material);
  for (std::size_t i = 0; i < balls.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      x(i, k) = balls[i].x[k];
      x_ref(i, k) = balls[i].x[k] - balls[i].u[k];
      v(i, k) = balls[i].v[k];
      w(i, k) = balls[i].w[k];
    }
    r(i) = balls[i].r;
    m(i) = balls[i].material;
  }
  Kokkos::deep_copy(p.x, x);
  Kokkos::deep_copy(p.x_ref, x_ref);
  Kokkos::deep_copy(p.v, v);
  Kokkos::deep_copy(p.omega, w);
  Kokkos::deep_copy(p.radius, r);
  Kokkos::deep_copy(p.material, m);
  return p;
}

// The box of the small scenes: 0.1 x 0.01 x 0.05 m, seen from -y.
const std::array<double, 3> kLo{0, 0, 0}, kHi{0.1, 0.01, 0.05};

render::RenderSettings small_settings(const std::string& field = "uz") {
  render::RenderSettings s;
  s.field = render::field_from_name(field).value();
  s.width = 400;
  s.range = std::array<double, 2>{-0.002, 0.002};
  s.draw_walls = false;
  return s;
}

render::RenderOptions no_legend() {
  render::RenderOptions o;
  o.legend = false;
  return o;
}

int max_channel_diff(const render::Rgba& a, const render::Rgb8& b) {
  int d = 0;
  for (int k = 0; k < 3; ++k)
    d = std::max(d, std::abs(int(a[k]) - int(b[k])));
  return d;
}
bool is_background(const render::Rgba& p, const render::RenderSettings& s) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(int(p[k]) - int(std::lround(s.background[k] * 255))) > 0)
      return false;
  return true;
}

// Pixel under the world point p.
render::Rgba pixel_at(const Image& im, const Renderer& r, const Eigen::Vector3d& p) {
  const Eigen::Vector2d q = r.camera().world_to_pixel(p);
  return im.pixel(static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())));
}

// Extent (in px) of the non-background run through pixel (cx, cy) along a row or a column.
int run_length(const Image& im, const render::RenderSettings& s, int cx, int cy, bool horizontal) {
  int n = 0;
  const int limit = horizontal ? im.width : im.height;
  const int c = horizontal ? cx : cy;
  for (int i = c; i >= 0; --i, ++n)
    if (is_background(horizontal ? im.pixel(i, cy) : im.pixel(cx, i), s))
      break;
  for (int i = c + 1; i < limit; ++i, ++n)
    if (is_background(horizontal ? im.pixel(i, cy) : im.pixel(cx, i), s))
      break;
  return n;
}

template <class Space>
class RenderTest : public ::testing::Test {};
TYPED_TEST_SUITE(RenderTest, test::Backends, BackendNames);

TYPED_TEST(RenderTest, SingleSphereAtItsPlaceSizeAndColor) {
  const auto settings = small_settings("uz");
  Renderer r(settings, kLo, kHi, {}, no_legend());
  // Default view: camera at -y, x to the right, z up; 0.1 m + 2 x 5% margin across 400 px.
  ASSERT_EQ(r.width(), 400);
  ASSERT_EQ(r.height(), 200);
  const double ppm = r.camera().pixels_per_metre();
  EXPECT_NEAR(ppm, 400 / 0.11, 1e-6);

  const Eigen::Vector3d c(0.03, 0.005, 0.02);
  const double radius = 0.004;
  const auto p = make_particles<TypeParam>({{{c.x(), c.y(), c.z()}, radius, {0, 0, 0.001}}});
  const Image im = r.render_frame(p, 0.5);
  ASSERT_EQ(im.width, 400);
  ASSERT_EQ(im.height, 200);

  const Eigen::Vector2d q = r.camera().world_to_pixel(c);
  EXPECT_NEAR(q.x(), (0.03 + 0.005) * ppm, 1e-6);        // x to the right
  EXPECT_NEAR(q.y(), 200 - (0.02 + 0.0025) * ppm, 1e-6); // z up
  const int cx = static_cast<int>(q.x()), cy = static_cast<int>(q.y());
  // Centre: faces the camera, so it shows the colour map's value exactly (u_z = 1 mm in
  // [-2, 2] mm -> t = 0.75).
  const render::Rgb8 expected = r.colors().color(0.001, -0.002, 0.002);
  EXPECT_EQ(expected, r.colors().at(render::ColorTable::index_of(0.75, 256)));
  EXPECT_LE(max_channel_diff(im.pixel(cx, cy), expected), 1)
      << int(im.pixel(cx, cy)[0]) << " " << int(im.pixel(cx, cy)[1]) << " "
      << int(im.pixel(cx, cy)[2]);
  // Size: the lit disc spans 2 r ppm pixels across and up.
  const double d = 2 * radius * ppm; // ~29 px
  EXPECT_NEAR(run_length(im, settings, cx, cy, true), d, 2.0);
  EXPECT_NEAR(run_length(im, settings, cx, cy, false), d, 2.0);
  // Darker towards the rim (lit sphere, not a flat disc).
  const auto rim = im.pixel(cx + static_cast<int>(0.85 * radius * ppm), cy);
  EXPECT_LT(int(rim[0]) + rim[1] + rim[2], int(expected[0]) + expected[1] + expected[2]);
  // Background elsewhere.
  EXPECT_TRUE(is_background(im.pixel(2, 2), settings));
  EXPECT_TRUE(is_background(im.pixel(cx + static_cast<int>(d), cy), settings));
  EXPECT_TRUE(is_background(im.pixel(cx, cy - static_cast<int>(d)), settings));
  EXPECT_TRUE(is_background(im.pixel(399, 199), settings));
  EXPECT_EQ(im.pixel(cx, cy)[3], 255);
}

TYPED_TEST(RenderTest, NearerSphereWinsWhicheverIsDrawnFirst) {
  auto settings = small_settings("material");
  Renderer r(settings, kLo, kHi, {}, no_legend());
  // Camera on the -y side: smaller y is nearer. The far sphere is larger and covers the near
  // one's centre in projection, so a wrong depth test would show its colour there.
  const Ball near_ball{{0.05, 0.002, 0.025}, 0.003, {0, 0, 0}, 0};
  const Ball far_ball{{0.056, 0.008, 0.025}, 0.008, {0, 0, 0}, 1};
  const render::Rgb8 near_color = r.colors().at(0), far_color = r.colors().at(1);
  ASSERT_GT(max_channel_diff({near_color[0], near_color[1], near_color[2], 255}, far_color), 40);
  for (bool near_first : {true, false}) {
    const auto p = make_particles<TypeParam>(near_first ? std::vector<Ball>{near_ball, far_ball}
                                                        : std::vector<Ball>{far_ball, near_ball});
    const Image im = r.render_frame(p, 0);
    const Eigen::Vector3d cn(near_ball.x[0], near_ball.x[1], near_ball.x[2]);
    const Eigen::Vector3d cf(far_ball.x[0], far_ball.x[1], far_ball.x[2]);
    EXPECT_LE(max_channel_diff(pixel_at(im, r, cn), near_color), 1) << "near first: " << near_first;
    EXPECT_LE(max_channel_diff(pixel_at(im, r, cf), far_color), 1) << "near first: " << near_first;
    // A point of the overlap left of the near centre: still the near sphere (bluish, not orange).
    const auto o = pixel_at(im, r, cn + Eigen::Vector3d(0.0015, 0, 0.001));
    EXPECT_GT(int(o[2]), int(o[0])) << "near first: " << near_first;
  }
}

TYPED_TEST(RenderTest, PerspectiveViewPlacesAndOccludes) {
  auto settings = small_settings("material");
  settings.projection = render::Projection::Perspective;
  settings.fov_deg = 40;
  Renderer r(settings, kLo, kHi, {}, no_legend());
  const Ball near_ball{{0.05, 0.002, 0.025}, 0.003, {0, 0, 0}, 0};
  const Ball far_ball{{0.056, 0.008, 0.025}, 0.008, {0, 0, 0}, 1};
  const auto p = make_particles<TypeParam>({far_ball, near_ball});
  const Image im = r.render_frame(p, 0);
  const Eigen::Vector3d cn(near_ball.x[0], near_ball.x[1], near_ball.x[2]);
  EXPECT_LE(max_channel_diff(pixel_at(im, r, cn), r.colors().at(0)), 2);
  EXPECT_LE(max_channel_diff(pixel_at(im, r, {0.056, 0.008, 0.025}), r.colors().at(1)), 2);
  EXPECT_TRUE(is_background(im.pixel(2, 2), settings));
  // Alone, the near sphere's apparent radius is r / distance (in px), within 2 px.
  const Image one = r.render_frame(make_particles<TypeParam>({near_ball}), 0);
  const Eigen::Vector2d q = r.camera().world_to_pixel(cn);
  const Eigen::Vector2d e = r.camera().world_to_pixel(cn + 0.003 * r.camera().up());
  EXPECT_NEAR(run_length(one, settings, int(q.x()), int(q.y()), false) / 2.0, (q - e).norm(), 1.5);
  EXPECT_NEAR(run_length(one, settings, int(q.x()), int(q.y()), true) / 2.0, (q - e).norm(), 1.5);
}

TYPED_TEST(RenderTest, ColorBarBandLeavesTheViewUntouched) {
  const auto settings = small_settings("uz");
  Renderer plain(settings, kLo, kHi, {}, no_legend());
  Renderer with_bar(settings, kLo, kHi, {});
  EXPECT_EQ(with_bar.view_height(), plain.height());
  EXPECT_EQ(with_bar.height(), plain.height() + render::legend_height(400));
  const auto p = make_particles<TypeParam>(
      {{{0.03, 0.005, 0.02}, 0.004, {0, 0, -0.001}}, {{0.07, 0.005, 0.03}, 0.003, {0, 0, 0.0015}}});
  const Image a = plain.render_frame(p, 0.25), b = with_bar.render_frame(p, 0.25);
  ASSERT_EQ(a.width, b.width);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      ASSERT_EQ(a.pixel(x, y), b.pixel(x, y)) << x << "," << y;
  int ink = 0;
  for (int y = a.height; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x)
      ink += !is_background(b.pixel(x, y), settings);
  EXPECT_GT(ink, 1000); // bar, ticks, labels and the time
}

TYPED_TEST(RenderTest, FieldKernelValues) {
  using Space = TypeParam;
  const auto p = make_particles<Space>(
      {{{0.01, 0.002, 0.01}, 0.001, {0.001, -0.002, 0.002}, 2, {3, 0, 4}, {0, 0, -7}},
       {{0.02, 0.003, 0.04}, 0.001, {0, 0, 0}, 0, {0, 0, 0}, {1, 2, 2}}});
  render::FieldView<Space> value("value", 2);
  auto run = [&](render::Field f, int layers = 4) {
    render::compute_field(p, f, layers, value);
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), value);
    return std::array<float, 2>{h(0), h(1)};
  };
  using F = render::Field;
  EXPECT_FLOAT_EQ(run(F::Ux)[0], 0.001f);
  EXPECT_FLOAT_EQ(run(F::Uy)[0], -0.002f);
  EXPECT_FLOAT_EQ(run(F::Uz)[0], 0.002f);
  EXPECT_FLOAT_EQ(run(F::U)[0], 0.003f);
  EXPECT_FLOAT_EQ(run(F::Speed)[0], 5.0f);
  EXPECT_FLOAT_EQ(run(F::Omega)[0], 7.0f);
  EXPECT_FLOAT_EQ(run(F::Omega)[1], 3.0f);
  EXPECT_FLOAT_EQ(run(F::Material)[0], 2.0f);
  // x_ref.z: 0.008 and 0.04 -> bands 0 and layers-1 (the top one is closed).
  EXPECT_FLOAT_EQ(run(F::Layers)[0], 0.0f);
  EXPECT_FLOAT_EQ(run(F::Layers)[1], 3.0f);
  const auto mm = render::field_range(value, 2);
  EXPECT_FLOAT_EQ(mm.min_val, 0.0f);
  EXPECT_FLOAT_EQ(mm.max_val, 3.0f);
}

TYPED_TEST(RenderTest, LayersAlternateWithReferenceHeight) {
  auto settings = small_settings("layers");
  settings.layers = 4;
  Renderer r(settings, kLo, kHi, {}, no_legend());
  std::vector<Ball> balls;
  for (int i = 0; i < 4; ++i) // one sphere per band, moved sideways since (x_ref differs)
    balls.push_back({{0.02 + 0.02 * i, 0.005, 0.006 + 0.012 * i}, 0.004, {0.004, 0, 0}});
  const auto p = make_particles<TypeParam>(balls);
  const Image im = r.render_frame(p, 0);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d c(balls[i].x[0], balls[i].x[1], balls[i].x[2]);
    EXPECT_LE(max_channel_diff(pixel_at(im, r, c), r.colors().at(i % 2)), 1) << "band " << i;
  }
}

TEST(Render, LayoutLeftArraysGiveTheSameImage) {
  const auto settings = small_settings("uz");
  Renderer r(settings, kLo, kHi, {}, no_legend());
  // Three spheres, interleaved (LayoutRight: strides 3, 1) and by columns (LayoutLeft: 1, n).
  const std::vector<double> xr = {0.02, 0.005, 0.02, 0.05, 0.004, 0.03, 0.08, 0.006, 0.015};
  std::vector<double> xl(9);
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      xl[k * 3 + i] = xr[i * 3 + k];
  const std::vector<double> radius = {0.004, 0.005, 0.003};
  const std::vector<float> value = {-0.001f, 0.0f, 0.0015f};
  render::SphereArrays a{3, xr.data(), 3, 1, radius.data(), value.data()};
  render::SphereArrays b{3, xl.data(), 1, 3, radius.data(), value.data()};
  const Image ia = r.render_host_arrays(a, 0), ib = r.render_host_arrays(b, 0);
  EXPECT_EQ(ia.rgba, ib.rgba);
  EXPECT_FALSE(is_background(pixel_at(ia, r, {0.08, 0.006, 0.015}), settings));
}

TEST(Render, EverySphereMethodDrawsTheSameScene) {
  using M = render::SphereMethod;
  for (M method : {M::Impostor, M::ImpostorQuads, M::Mesh}) {
    for (const char* projection : {"orthographic", "perspective"}) {
      auto settings = small_settings("material");
      settings.projection = render::projection_from_name(projection).value();
      render::RenderOptions o = no_legend();
      o.spheres = method;
      Renderer r(settings, kLo, kHi, {}, o);
      // Far sphere (material 1) first in the arrays, the nearer one (material 0) second.
      const std::vector<double> x = {0.056, 0.008, 0.025, 0.05, 0.002, 0.025};
      const std::vector<double> radius = {0.008, 0.003};
      const std::vector<float> value = {1.0f, 0.0f};
      const Image im = r.render_host_arrays({2, x.data(), 3, 1, radius.data(), value.data()}, 0);
      const int tol = method == M::Mesh ? 4 : 2; // mesh normals are interpolated
      const std::string what = std::string(projection) + " method " + std::to_string(int(method));
      EXPECT_LE(max_channel_diff(pixel_at(im, r, {0.05, 0.002, 0.025}), r.colors().at(0)), tol)
          << what;
      EXPECT_LE(max_channel_diff(pixel_at(im, r, {0.056, 0.008, 0.025}), r.colors().at(1)), tol)
          << what;
      const Eigen::Vector2d q = r.camera().world_to_pixel({0.056, 0.008, 0.025});
      const Eigen::Vector2d e =
          r.camera().world_to_pixel(Eigen::Vector3d(0.056, 0.008, 0.025) + 0.008 * r.camera().up());
      EXPECT_NEAR(run_length(im, settings, int(q.x()), int(q.y()), false) / 2.0, (q - e).norm(),
                  1.5)
          << what;
      EXPECT_TRUE(is_background(im.pixel(2, 2), settings)) << what;
    }
  }
}

TEST(Render, SupersamplingKeepsPlaceSizeAndCenterColor) {
  const auto settings = small_settings("uz");
  render::RenderOptions o = no_legend();
  o.supersample = 2;
  Renderer r(settings, kLo, kHi, {}, o);
  ASSERT_EQ(r.width(), 400);
  ASSERT_EQ(r.height(), 200);
  const std::vector<double> x = {0.03, 0.005, 0.02};
  const std::vector<double> radius = {0.004};
  const std::vector<float> value = {0.001f};
  const Image im = r.render_host_arrays({1, x.data(), 3, 1, radius.data(), value.data()}, 0);
  const Eigen::Vector2d q = r.camera().world_to_pixel({0.03, 0.005, 0.02});
  const int cx = static_cast<int>(q.x()), cy = static_cast<int>(q.y());
  EXPECT_LE(max_channel_diff(im.pixel(cx, cy), r.colors().color(0.001, -0.002, 0.002)), 1);
  const double d = 2 * 0.004 * r.camera().pixels_per_metre();
  EXPECT_NEAR(run_length(im, settings, cx, cy, true), d, 2.0);
  // Against the same frame drawn once per pixel: the interior agrees, the rim is blended with
  // the background (differs a lot) on both sides.
  Renderer plain(settings, kLo, kHi, {}, no_legend());
  const Image ref = plain.render_host_arrays({1, x.data(), 3, 1, radius.data(), value.data()}, 0);
  int blended = 0, off_rim = 0;
  for (int j = 0; j < im.height; ++j)
    for (int i = 0; i < im.width; ++i) {
      const auto a = im.pixel(i, j), b = ref.pixel(i, j);
      if (max_channel_diff(a, {b[0], b[1], b[2]}) <= 40)
        continue;
      ++blended;
      off_rim += std::abs(std::hypot(i + 0.5 - q.x(), j + 0.5 - q.y()) - d / 2) > 1.5;
    }
  EXPECT_GE(blended, 20); // of the ~90 pixels on the rim
  EXPECT_EQ(off_rim, 0);
  o.supersample = 9;
  EXPECT_THROW(Renderer(settings, kLo, kHi, {}, o), render::RenderError);
}

TYPED_TEST(RenderTest, AutomaticOrFixedRange) {
  auto settings = small_settings("uz");
  settings.range.reset(); // automatic: this frame's min/max
  Renderer r(settings, kLo, kHi, {}, no_legend());
  const auto p = make_particles<TypeParam>({{{0.02, 0.005, 0.02}, 0.004, {0, 0, -0.003}},
                                            {{0.05, 0.005, 0.02}, 0.004, {0, 0, 0.001}},
                                            {{0.08, 0.005, 0.02}, 0.004, {0, 0, 0.0}}});
  Image im = r.render_frame(p, 0);
  EXPECT_NEAR(r.last_range()[0], -0.003, 1e-9);
  EXPECT_NEAR(r.last_range()[1], 0.001, 1e-9);
  // Ends of the range: the first and the last table entries.
  EXPECT_LE(max_channel_diff(pixel_at(im, r, {0.02, 0.005, 0.02}), r.colors().at(0)), 1);
  EXPECT_LE(max_channel_diff(pixel_at(im, r, {0.05, 0.005, 0.02}), r.colors().at(255)), 1);
  r.set_range(std::array<double, 2>{-0.01, 0.01});
  im = r.render_frame(p, 0);
  EXPECT_EQ(r.last_range(), (std::array<double, 2>{-0.01, 0.01}));
  EXPECT_LE(
      max_channel_diff(pixel_at(im, r, {0.08, 0.005, 0.02}), r.colors().color(0, -0.01, 0.01)), 1);
  EXPECT_THROW(r.set_range(std::array<double, 2>{1, 1}), render::RenderError);
}

TEST(Render, WallsAreClippedOutlinesThatMove) {
  auto settings = small_settings("uz");
  settings.draw_walls = true;
  render::WallPlane shelf;
  shelf.point = {0, 0, 0.02};
  shelf.normal = {0, 0, 1}; // horizontal: seen edge-on from -y, a line at z = 0.02
  Renderer r(settings, kLo, kHi, {shelf}, no_legend());
  const render::SphereArrays none{};
  auto dark_at = [&](const Image& im, double z) {
    return !is_background(pixel_at(im, r, {0.05, 0.0, z}), settings);
  };
  const Image a = r.render_host_arrays(none, 0);
  EXPECT_TRUE(dark_at(a, 0.02));
  EXPECT_FALSE(dark_at(a, 0.03));
  EXPECT_TRUE(is_background(pixel_at(a, r, {-0.003, 0.0, 0.02}), settings)); // clipped to the box
  shelf.point = {0, 0, 0.03};
  r.set_walls({shelf});
  const Image b = r.render_host_arrays(none, 0);
  EXPECT_FALSE(dark_at(b, 0.02));
  EXPECT_TRUE(dark_at(b, 0.03));
}

TEST(Render, PngRoundTrip) {
  const auto settings = small_settings("uz");
  Renderer r(settings, kLo, kHi, {});
  const std::vector<double> x = {0.02, 0.005, 0.02, 0.05, 0.004, 0.03};
  const std::vector<double> radius = {0.004, 0.005};
  const std::vector<float> value = {-0.001f, 0.0015f};
  const Image im = r.render_host_arrays({2, x.data(), 3, 1, radius.data(), value.data()}, 1.5);
  const std::string path =
      ::testing::TempDir() + "render_roundtrip_" + std::to_string(::getpid()) + ".png";
  render::write_png(path, im);
  EXPECT_NE(std::fopen((path + ".tmp").c_str(), "rb") != nullptr, true);
  const Image back = render::read_png(path);
  EXPECT_EQ(back.width, r.width());
  EXPECT_EQ(back.height, r.height());
  EXPECT_EQ(back.rgba, im.rgba);
  std::remove(path.c_str());
  EXPECT_THROW(render::read_png(path), render::RenderError);
  EXPECT_THROW(render::write_png("/nonexistent-dir/x.png", im), render::RenderError);
}

TEST(Render, ImpossibleContextThrowsRenderError) {
  render::RenderOptions o = no_legend();
  o.gl_major = 99;
  o.gl_minor = 0;
  try {
    Renderer r(small_settings(), kLo, kHi, {}, o);
    FAIL() << "no RenderError";
  } catch (const render::RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("OSMesa could not create an OpenGL 99.0"),
              std::string::npos)
        << e.what();
  }
  auto huge = small_settings();
  huge.width = 100000; // beyond GL_MAX_RENDERBUFFER_SIZE
  EXPECT_THROW(Renderer(huge, kLo, kHi, {}, no_legend()), render::RenderError);
  auto bad = small_settings();
  bad.up = {0, 1, 0}; // parallel to the view direction
  EXPECT_THROW(Renderer(bad, kLo, kHi, {}, no_legend()), render::RenderError);
}

TEST(Render, CameraFitsTheBoxFromMinusY) {
  render::CameraSettings s;
  const auto c = render::Camera::fit(s, {0, 0, 0}, {0.2, 0.01, 0.1}, 1600, 0);
  EXPECT_EQ(c.height(), 800);
  EXPECT_LT(c.eye().y(), 0);
  const Eigen::Vector2d lo = c.world_to_pixel({0, 0.005, 0}),
                        hi = c.world_to_pixel({0.2, 0.005, 0.1});
  EXPECT_NEAR(lo.x(), 0.01 * c.pixels_per_metre(), 1e-6);        // left, with the margin
  EXPECT_NEAR(lo.y(), 800 - 0.005 * c.pixels_per_metre(), 1e-6); // bottom
  EXPECT_NEAR(hi.x(), 1600 - 0.01 * c.pixels_per_metre(), 1e-6);
  EXPECT_NEAR(hi.y(), 0.005 * c.pixels_per_metre(), 1e-6);
  // A fixed height letterboxes: same scale along the tighter axis.
  const auto d = render::Camera::fit(s, {0, 0, 0}, {0.2, 0.01, 0.1}, 1600, 1200);
  EXPECT_NEAR(d.pixels_per_metre(), c.pixels_per_metre(), 1e-9);
}

TEST(Render, PlaneClippedToBox) {
  const std::array<double, 3> lo{0, 0, 0}, hi{1, 1, 1};
  EXPECT_EQ(render::clip_plane_to_box({0, 0, 0}, {0, 0, 1}, lo, hi).size(), 4u); // on a face
  EXPECT_EQ(render::clip_plane_to_box({0, 0, 0.5}, {0, 0, 1}, lo, hi).size(), 4u);
  EXPECT_EQ(render::clip_plane_to_box({0.5, 0.5, 0.5}, {1, 1, 1}, lo, hi).size(), 6u); // hexagon
  EXPECT_EQ(render::clip_plane_to_box({0, 0, 2}, {0, 0, 1}, lo, hi).size(), 0u);
}

// One name per enum value, each way (render/render_settings.hpp); other names are refused.
TEST(Render, NameTablesGoBothWays) {
  for (const auto& n : render::kFieldNames) {
    EXPECT_EQ(render::name_of(n.value), n.name);
    EXPECT_EQ(render::field_from_name(n.name), n.value);
    EXPECT_EQ(render::field_info(n.value).key, n.name);
  }
  for (const auto& n : render::kColormapNames)
    EXPECT_EQ(render::colormap_from_name(render::name_of(n.value)), n.value);
  for (const auto& n : render::kProjectionNames)
    EXPECT_EQ(render::projection_from_name(render::name_of(n.value)), n.value);
  EXPECT_FALSE(render::field_from_name("temperature"));
  EXPECT_FALSE(render::field_from_name("UZ"));
  EXPECT_FALSE(render::colormap_from_name("jet"));
  EXPECT_FALSE(render::projection_from_name("fisheye"));
  EXPECT_EQ(render::kFieldNames.size(), 8u);
}

TEST(Render, ColorTablesAndTicks) {
  const auto v = render::ColorTable::continuous(render::Colormap::Viridis);
  EXPECT_EQ(v.size(), 256);
  EXPECT_EQ(v.at(0), (render::Rgb8{68, 1, 84})); // published first entry 0.267004 0.004874 0.329415
  EXPECT_EQ(v.at(255), (render::Rgb8{253, 231, 37})); // last 0.993248 0.906157 0.143936
  const auto g = render::ColorTable::continuous(render::Colormap::Gray);
  for (int i = 1; i < 256; ++i)
    EXPECT_GE(g.at(i)[0], g.at(i - 1)[0]);
  EXPECT_LT(g.at(0)[0], 40);
  EXPECT_GT(g.at(255)[0], 220);
  double step = 0;
  const auto t = render::nice_ticks(-4.1, 0.2, 6, &step);
  EXPECT_DOUBLE_EQ(step, 1);
  EXPECT_EQ(t, (std::vector<double>{-4, -3, -2, -1, 0}));
  EXPECT_EQ(render::format_tick(-0.0, 0.5), "0.0");
  EXPECT_EQ(render::format_tick(0.25, 0.05), "0.25");
  EXPECT_EQ(render::format_tick(-1.5, 0.5), "\xE2\x88\x92"
                                            "1.5");
  EXPECT_EQ(render::format_time(0.12341), "t = 0.1234 s");
}

} // namespace
