// Push-stage benchmark: loads a settled pack into the retaining-wall scene, switches on the push
// stage's physics (friction, rolling variant, moving wall at full speed) and times a fixed
// number of steps with the per-phase profile of Simulation::step().
//   bench_push SCENE PACK [--variant psi30] [--steps 2000] [--warmup 200] [--backend serial|openmp]
// Prints ns per particle-step in total and per phase, and the kernel instantiation.
#include "app/stage_control.hpp"
#include "app/kokkos_session.hpp"
#include "kernels/simulation.hpp"
#include "scene/pack_io.hpp"
#include "scene/scene.hpp"

#include <CLI/CLI.hpp>
#include <Kokkos_Core.hpp>

#include <cstdio>
#include <ctime>

namespace {

struct Options {
  std::string scene, pack, variant = "psi30", backend = "serial";
  long steps = 2000, warmup = 200, sort_interval = 1000;
  int threads = 1;
};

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
  sim.set_sort_interval(o.sort_interval);
  sim.set_contact_table(stage_contact_table(sc, *push));
  sim.set_dt(stage_dt(sc, *push));
  int wall = -1;
  for (size_t w = 0; w < sc.walls.size(); ++w)
    if (sc.walls[w].name == push->move_wall) wall = static_cast<int>(w);
  sim.set_wall_velocity(wall, {push->wall_velocity[0], push->wall_velocity[1], push->wall_velocity[2]});
  for (long s = 0; s < o.warmup; ++s) sim.step(false);
  sim.set_profiling(true);
  sim.reset_profile();
  Kokkos::fence();
  Kokkos::Timer timer;
  const std::clock_t cpu0 = std::clock();
  for (long s = 0; s < o.steps; ++s) sim.step(false);
  Kokkos::fence();
  const double seconds = timer.seconds();
  // CPU time of the process: on a loaded machine a steadier measure than wall time (Serial).
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  const auto& p = sim.profile();
  const double per = 1e9 / (static_cast<double>(o.steps) * sim.n());
  std::printf("bench_push: %s threads=%d variant=%s particles=%d steps=%ld dt=%.4g kernel=%s\n",
              o.backend.c_str(), o.threads, o.variant.c_str(), sim.n(), o.steps, sim.dt(),
              sim.kernel_name().c_str());
  std::printf("  total      %8.2f ns/particle-step (CPU time: %.2f ns/particle-step/thread)\n",
              seconds * per, cpu * per / o.threads);
  std::printf("  forces     %8.2f\n  neighbor   %8.2f  (%ld builds)\n  integrate  %8.2f\n",
              p.forces * per, p.neighbor * per, p.builds, p.integrate * per);
  std::printf("  neighbours per particle %.2f (half list, capacity %d), spatial sorts %ld\n",
              sim.neighbors().mean_count(), sim.neighbors().capacity, sim.sorts());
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
  app.add_option("--sort-interval", o.sort_interval, "steps between spatial sorts (0 = never)");
  app.add_option("--threads", o.threads);
  CLI11_PARSE(app, argc, argv);
  const auto scene = rolldem::scene::parse_scene_file(o.scene, false);
  rolldem::KokkosSession kokkos(o.backend == "serial" ? 1 : o.threads);
#ifdef KOKKOS_ENABLE_OPENMP
  if (o.backend == "openmp") return run<Kokkos::OpenMP>(scene, o);
#endif
  return run<Kokkos::Serial>(scene, o);
}
