// Push-stage benchmark: loads a settled pack into the retaining-wall scene, switches on the push
// stage's physics (friction, rolling variant, moving wall at full speed) and times a fixed
// number of steps with the per-phase profile of Simulation::step().
//   bench_push SCENE PACK [--variant psi30] [--steps 2000] [--warmup 200] [--backend serial|openmp]
//              [--series FILE --every N]
// Prints ns per particle-step in total and per phase, and the kernel instantiation.
// --series: instead of timing, records the moving wall's load every N steps from the pack on
// (no warm-up) and writes P(t) of eq. (6) to FILE (bench/compare_liggghts.sh compares it).
#include "app/stage_control.hpp"
#include "app/kokkos_session.hpp"
#include "kernels/simulation.hpp"
#include "scene/pack_io.hpp"
#include "scene/scene.hpp"

#include <CLI/CLI.hpp>
#include <Kokkos_Core.hpp>

#include <cstdio>
#include <fstream>

namespace {

struct Options {
  std::string scene, pack, variant = "psi30", backend = "serial", series;
  long steps = 2000, warmup = 200, every = 100;
  int threads = 1;
};

// P(t) of the moving wall from the pack on: step, wall position, force of the spheres on the
// wall along x, highest contact z, contacts, P (eq. 6).
template <class Exec>
int write_series(rolldem::Simulation<Exec>& sim, int wall, const Options& o) {
  using namespace rolldem;
  std::ofstream out(o.series);
  out << "# bench_push --series: " << o.backend << " variant " << o.variant << " dt " << sim.dt() << "\n"
      << "# step wall_x force_x_on_wall contact_z_max contacts pressure\n";
  const Vec3 normal = sim.walls().w[wall].normal;
  auto row = [&](long step) {
    const WallLoad load = sim.wall_loads()[wall];
    char buf[200];
    std::snprintf(buf, sizeof buf, "%ld %.9g %.9g %.9g %d %.9g\n", step, sim.walls().w[wall].point.x,
                  load.force.x, load.max_contact_z, load.contacts, wall_pressure(load, normal));
    out << buf;
  };
  row(0);
  for (long s = 1; s <= o.steps; ++s) {
    const bool record = s % o.every == 0;
    sim.step(record);
    if (record) row(s);
  }
  if (!out.flush()) {
    std::fprintf(stderr, "bench_push: cannot write %s\n", o.series.c_str());
    return 1;
  }
  std::printf("bench_push: %s %s: %ld steps, P(t) every %ld steps in %s\n", o.backend.c_str(),
              o.variant.c_str(), o.steps, o.every, o.series.c_str());
  return 0;
}

template <class Exec>
int run(const rolldem::scene::Scene& base, const Options& o) {
  using namespace rolldem;
  const scene::Stage* push = nullptr;
  for (const auto& st : base.stages)
    if (!st.move_wall.empty()) push = &st;
  if (!push) {
    std::fprintf(stderr, "bench_push: the scene has no stage that moves a wall\n");
    return 2;
  }
  std::vector<scene::MaterialOverride> overrides;
  for (const auto& v : base.variants)
    if (v.name == o.variant) overrides = v.materials;
  scene::Scene sc = with_overrides(base, overrides);
  sc.particles = scene::read_pack(o.pack).particles;
  Simulation<Exec> sim(sc);
  sim.set_contact_table(stage_contact_table(sc, *push));
  sim.set_dt(stage_dt(sc, *push));
  int wall = -1;
  for (size_t w = 0; w < sc.walls.size(); ++w)
    if (sc.walls[w].name == push->move_wall) wall = static_cast<int>(w);
  const Vec3 wall_v{push->wall_velocity[0], push->wall_velocity[1], push->wall_velocity[2]};
  sim.set_wall_velocity(wall, wall_v);
  if (!o.series.empty()) return write_series(sim, wall, o);
  for (long s = 0; s < o.warmup; ++s) sim.step(false);
  sim.set_profiling(true);
  sim.reset_profile();
  Kokkos::fence();
  Kokkos::Timer timer;
  for (long s = 0; s < o.steps; ++s) sim.step(false);
  Kokkos::fence();
  const double seconds = timer.seconds();
  const auto& p = sim.profile();
  const double per = 1e9 / (static_cast<double>(o.steps) * sim.n());
  std::printf("bench_push: %s threads=%d variant=%s particles=%d steps=%ld dt=%.4g skin=%.4g kernel=%s\n",
              o.backend.c_str(), o.threads, o.variant.c_str(), sim.n(), o.steps, sim.dt(),
              sim.neighbors().skin, sim.kernel_name().c_str());
  std::printf("  total      %8.2f ns/particle-step\n", seconds * per);
  std::printf("  forces     %8.2f\n  neighbor   %8.2f  (%ld builds)\n  integrate  %8.2f\n",
              p.forces * per, p.neighbor * per, p.builds, p.integrate * per);
  std::printf("  neighbors per particle %.2f (capacity %d)\n", sim.neighbors().mean_count(),
              sim.neighbors().capacity);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"push-stage benchmark"};
  Options o;
  app.add_option("scene", o.scene)->required()->check(CLI::ExistingFile);
  app.add_option("pack", o.pack)->required()->check(CLI::ExistingFile);
  app.add_option("--variant", o.variant);
  app.add_option("--steps", o.steps);
  app.add_option("--warmup", o.warmup);
  app.add_option("--backend", o.backend);
  app.add_option("--threads", o.threads);
  app.add_option("--series", o.series, "write P(t) to this file instead of timing");
  app.add_option("--every", o.every, "steps between P(t) rows")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  const auto scene = rolldem::scene::parse_scene_file(o.scene, false);
  rolldem::KokkosSession kokkos(o.backend == "serial" ? 1 : o.threads);
#ifdef KOKKOS_ENABLE_OPENMP
  if (o.backend == "openmp") return run<Kokkos::OpenMP>(scene, o);
#endif
  return run<Kokkos::Serial>(scene, o);
}
