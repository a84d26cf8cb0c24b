// bench_render: renders a random cloud of spheres with rolldem_render and prints ms/frame, split
// into field kernel / GL draw / readback+text / PNG write.
//
//   bench_render [--frames N] [--particles N] [--width PX] [--height PX] [--field uz]
//                [--colormap viridis] [--projection perspective] [--view X,Y,Z] [--quads|--mesh]
//                [--background R,G,B] [--supersample N] [--no-legend] [--keep DIR]
//
// The cloud: N spheres (default 27,000) placed at random in a 0.2 x 0.01 x 0.1 m box, radii
// uniform in [0.75, 1.25] mm, with a smooth displacement field from x_ref and random velocities.
#include "kernels/particles.hpp"
#include "render/renderer.hpp"

#include <Kokkos_Core.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

namespace {
using Device = Kokkos::DefaultExecutionSpace::device_type;
using Clock = std::chrono::steady_clock;

rolldem::ParticleViews<Device> make_cloud(int n, unsigned seed) {
  rolldem::ParticleViews<Device> p(n);
  auto x = Kokkos::create_mirror_view(p.x);
  auto x_ref = Kokkos::create_mirror_view(p.x_ref);
  auto v = Kokkos::create_mirror_view(p.v);
  auto w = Kokkos::create_mirror_view(p.omega);
  auto r = Kokkos::create_mirror_view(p.radius);
  auto m = Kokkos::create_mirror_view(p.material);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0, 0.2), uy(0, 0.01), uz(0, 0.1), ur(0.75e-3, 1.25e-3),
      noise(-1, 1);
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < n; ++i) {
    const double px = ux(rng), py = uy(rng), pz = uz(rng);
    x(i, 0) = px;
    x(i, 1) = py;
    x(i, 2) = pz;
    // A settling-like field: up to -4 mm at the top right, some sideways flow, a little noise.
    const double dz = -4e-3 * (px / 0.2) * (pz / 0.1) + 0.2e-3 * noise(rng);
    const double dx = 1.5e-3 * std::sin(pi * px / 0.2) * (pz / 0.1);
    x_ref(i, 0) = px - dx;
    x_ref(i, 1) = py;
    x_ref(i, 2) = pz - dz;
    for (int k = 0; k < 3; ++k) {
      v(i, k) = 0.1 * noise(rng);
      w(i, k) = 50 * noise(rng);
    }
    r(i) = ur(rng);
    m(i) = px < 0.1 ? 0 : 1;
  }
  Kokkos::deep_copy(p.x, x);
  Kokkos::deep_copy(p.x_ref, x_ref);
  Kokkos::deep_copy(p.v, v);
  Kokkos::deep_copy(p.omega, w);
  Kokkos::deep_copy(p.radius, r);
  Kokkos::deep_copy(p.material, m);
  return p;
}

double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
} // namespace

int main(int argc, char** argv) {
  Kokkos::initialize(argc, argv);
  int rc = 0;
  {
    int frames = 10, particles = 27000;
    rolldem::render::RenderSettings settings;
    settings.field = rolldem::render::Field::Uz;
    rolldem::render::RenderOptions options;
    std::string keep;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= argc) {
          std::fprintf(stderr, "bench_render: %s needs a value\n", a.c_str());
          std::exit(2);
        }
        return argv[++i];
      };
      auto named = [&](auto value) {
        if (!value) {
          std::fprintf(stderr, "bench_render: unknown %s %s (see docs/scene-file.md, [render])\n",
                       a.c_str(), argv[i]);
          std::exit(2);
        }
        return *value;
      };
      if (a == "--frames")
        frames = std::atoi(next().c_str());
      else if (a == "--particles")
        particles = std::atoi(next().c_str());
      else if (a == "--width")
        settings.width = std::atoi(next().c_str());
      else if (a == "--height")
        settings.height = std::atoi(next().c_str());
      else if (a == "--field")
        settings.field = named(rolldem::render::field_from_name(next()));
      else if (a == "--colormap")
        settings.colormap = named(rolldem::render::colormap_from_name(next()));
      else if (a == "--projection")
        settings.projection = named(rolldem::render::projection_from_name(next()));
      else if (a == "--view") {
        const std::string v = next();
        if (std::sscanf(v.c_str(), "%lf,%lf,%lf", &settings.view_direction[0],
                        &settings.view_direction[1], &settings.view_direction[2]) != 3) {
          std::fprintf(stderr, "bench_render: --view needs x,y,z\n");
          std::exit(2);
        }
      } else if (a == "--background") {
        const std::string v = next();
        if (std::sscanf(v.c_str(), "%lf,%lf,%lf", &settings.background[0], &settings.background[1],
                        &settings.background[2]) != 3) {
          std::fprintf(stderr, "bench_render: --background needs r,g,b in [0, 1]\n");
          std::exit(2);
        }
      } else if (a == "--mesh")
        options.spheres = rolldem::render::SphereMethod::Mesh;
      else if (a == "--quads")
        options.spheres = rolldem::render::SphereMethod::ImpostorQuads;
      else if (a == "--supersample")
        options.supersample = std::atoi(next().c_str());
      else if (a == "--no-legend")
        options.legend = false;
      else if (a == "--keep")
        keep = next();
      else {
        std::fprintf(stderr, "bench_render: unknown argument %s (see the source's header)\n",
                     a.c_str());
        std::exit(2);
      }
    }
    try {
      const auto p = make_cloud(particles, 12345);
      const rolldem::render::WallPlane floor{{0, 0, 0}, {0, 0, 1}}, left{{0, 0, 0}, {1, 0, 0}},
          right{{0.2, 0, 0}, {-1, 0, 0}};
      const auto t_setup = Clock::now();
      rolldem::render::Renderer renderer(settings, {0, 0, 0}, {0.2, 0.01, 0.1},
                                         {floor, left, right}, options);
      const double setup_ms = ms(t_setup, Clock::now());
      std::printf("bench_render: %d spheres, %d x %d px (view %d x %d), field %s, %s, %s\n",
                  particles, renderer.width(), renderer.height(), renderer.width(),
                  renderer.view_height(), std::string(name_of(settings.field)).c_str(),
                  options.spheres == rolldem::render::SphereMethod::Mesh
                      ? "instanced icosphere meshes"
                  : options.spheres == rolldem::render::SphereMethod::ImpostorQuads
                      ? "ray-cast impostors on instanced quads"
                      : "ray-cast impostors (geometry shader)",
                  Kokkos::DefaultExecutionSpace::name());
      std::printf("  %s; renderer set-up %.1f ms\n", renderer.gl_description().c_str(), setup_ms);
      const std::string png = (keep.empty() ? std::string("/tmp") : keep) + "/bench_render.png";
      // One warm-up frame (shader JIT, first allocations), not counted.
      rolldem::render::write_png(png, renderer.render_frame(p, 0.0));
      double field = 0, draw = 0, draw_cpu = 0, readback = 0, write = 0, total = 0;
      for (int f = 0; f < frames; ++f) {
        const auto t0 = Clock::now();
        const auto& image = renderer.render_frame(p, 0.1234 + f * 1e-3);
        const auto t1 = Clock::now();
        rolldem::render::write_png(png, image);
        const auto t2 = Clock::now();
        const auto& t = renderer.last_timings();
        field += t.field_ms;
        draw += t.draw_ms;
        draw_cpu += t.draw_cpu_ms;
        readback += t.readback_ms;
        write += ms(t1, t2);
        total += ms(t0, t2);
      }
      const double k = frames > 0 ? 1.0 / frames : 0;
      std::printf("  ms/frame over %d frames: field kernel %.2f | GL draw %.2f (CPU %.2f) |"
                  " readback+text %.2f | PNG write %.2f | total %.2f (render_frame %.2f)\n",
                  frames, field * k, draw * k, draw_cpu * k, readback * k, write * k, total * k,
                  (field + draw + readback) * k);
      std::printf("  last frame: %s\n", png.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_render: %s\n", e.what());
      rc = 1;
    }
  }
  Kokkos::finalize();
  return rc;
}
