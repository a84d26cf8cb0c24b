// Push-stage benchmark: loads a settled pack into the retaining-wall scene, switches on the push
// stage's physics (friction, rolling variant, moving wall at full speed) and times a fixed
// number of steps with the per-phase profile of Simulation::step().
//   bench_push SCENE PACK [--variant psi30] [--steps 2000] [--warmup 200] [--backend
//   serial|openmp|cuda]
//              [--precision double|mixed|float] [--series FILE --every N]
// Prints ns per particle-step in total (wall and process CPU time) and per phase, and the kernel
// instantiation, then an estimate of the bytes a step moves per particle (bench/memory_floor.hpp)
// against a triad's bandwidth measured in the same process (--no-triad skips it).
// --sort-interval N: steps between spatial sorts (0 = never).
// --series: instead of timing, records the moving wall's load every N steps from the pack on
// (no warm-up) and writes P(t) of eq. (6) to FILE (bench/compare_liggghts.sh compares it).
#include "bench/memory_floor.hpp"
#include "kernels/kokkos_session.hpp"
#include "setup/push_scene.hpp"
#include "setup/simulation_config.hpp"

#include <CLI/CLI.hpp>
#include <Kokkos_Core.hpp>

#include <cstdio>
#include <ctime>
#include <fstream>
#include <stdexcept>

namespace {

struct Options {
  std::string scene, pack, variant = "psi30", backend = "serial", series;
  std::string precision; // empty: the scene's
  long steps = 2000, warmup = 200, every = 100, sort_interval = 1000;
  int threads = 1;
  bool triad = true;
};

// P(t) of the moving wall from the pack on: step, wall position, force of the spheres on the
// wall along x, highest contact z, contacts, P (eq. 6).
template <class Exec, class P>
int write_series(rolldem::Simulation<Exec, P>& sim, int wall, const Options& o) {
  using namespace rolldem;
  std::ofstream out(o.series);
  out << "# bench_push --series: " << o.backend << " variant " << o.variant << " dt " << sim.dt()
      << "\n"
      << "# step wall_x force_x_on_wall contact_z_max contacts pressure\n";
  const Vec3 normal = sim.walls().w[wall].normal;
  auto row = [&](long step) {
    const WallLoad load = sim.wall_loads()[wall];
    char buf[200];
    std::snprintf(buf, sizeof buf, "%ld %.9g %.9g %.9g %d %.9g\n", step,
                  sim.walls().w[wall].point.x, load.force.x, load.max_contact_z, load.contacts,
                  wall_pressure(load, normal));
    out << buf;
  };
  row(0);
  for (long s = 1; s <= o.steps; ++s) {
    const bool record = s % o.every == 0;
    sim.step(record);
    if (record)
      row(s);
  }
  if (!out.flush()) {
    std::fprintf(stderr, "bench_push: cannot write %s\n", o.series.c_str());
    return 1;
  }
  std::printf("bench_push: %s %s: %ld steps, P(t) every %ld steps in %s\n", o.backend.c_str(),
              o.variant.c_str(), o.steps, o.every, o.series.c_str());
  return 0;
}

template <class Exec, class P>
int run_in(const Options& o, const rolldem::PushScene& ps) {
  using namespace rolldem;
  Simulation<Exec, P> sim(simulation_config(ps.scene));
  sim.set_sort_interval(o.sort_interval);
  start_push(sim, ps);
  if (!o.series.empty())
    return write_series(sim, ps.wall, o);
  for (long s = 0; s < o.warmup; ++s)
    sim.step(false);
  sim.set_profiling(true);
  sim.reset_profile();
  Kokkos::fence();
  Kokkos::Profiling::pushRegion("rolldem::bench::steps");
  Kokkos::Timer timer;
  const std::clock_t cpu0 = std::clock();
  for (long s = 0; s < o.steps; ++s)
    sim.step(false);
  Kokkos::fence();
  const double seconds = timer.seconds();
  // CPU time of the process: on a loaded machine a steadier measure than wall time (Serial).
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  Kokkos::Profiling::popRegion();
  const auto& p = sim.profile();
  const double per = 1e9 / (static_cast<double>(o.steps) * sim.n());
  std::printf(
      "bench_push: %s threads=%d variant=%s particles=%d steps=%ld dt=%.4g skin=%.4g kernel=%s\n",
      o.backend.c_str(), o.threads, o.variant.c_str(), sim.n(), o.steps, sim.dt(),
      sim.neighbors().skin, sim.kernel_name().c_str());
  std::printf("  total      %8.2f ns/particle-step (CPU time: %.2f ns/particle-step/thread)\n",
              seconds * per, cpu * per / o.threads);
  std::printf("  forces     %8.2f\n  neighbor   %8.2f  (%ld builds)\n  integrate  %8.2f\n",
              p.forces * per, p.neighbor * per, p.builds, p.integrate * per);
  std::printf("  neighbours per particle %.2f (half list, capacity %d), spatial sorts %ld\n",
              sim.neighbors().mean_count(), sim.neighbors().capacity, sim.sorts());
  const auto traffic = bench::step_traffic(sizeof(typename P::state), sizeof(typename P::force),
                                           sim.features().friction, sim.neighbors().rolling_history,
                                           sim.neighbors().mean_count());
  const double bytes_per_second = traffic.total() / (seconds * per * 1e-9);
  std::printf("  memory     %8.0f B/particle-step (estimate, every access a miss: %.0f per "
              "particle + %.0f per slot) = %.1f GB/s at this speed\n",
              traffic.total(), traffic.per_particle, traffic.per_slot, bytes_per_second * 1e-9);
  if (o.triad) {
    const double triad = bench::triad_bandwidth<Exec>();
    std::printf("  triad      %8.1f GB/s in this process: the step's estimate is %.0f %% of it\n",
                triad * 1e-9, 100 * bytes_per_second / triad);
  }
  return 0;
}

template <class Exec>
int run(const Options& o) {
  using namespace rolldem;
  const PushScene ps = load_push(o.scene, o.pack, o.variant);
  const Precision p =
      o.precision.empty() ? ps.scene.simulation.precision : precision_of(o.precision);
  if (!precision_built(p))
    throw std::runtime_error(std::string("precision ") + precision_name(p) + " is not built in");
  return with_precision(p, [&](auto policy) { return run_in<Exec, decltype(policy)>(o, ps); });
}

} // namespace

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
  app.add_option("--precision", o.precision, "kernel precision (default: the scene's)")
      ->check(CLI::IsMember({"double", "mixed", "float"}));
  app.add_flag("!--no-triad", o.triad, "skip the triad bandwidth measurement");
  app.add_option("--series", o.series, "write P(t) to this file instead of timing");
  app.add_option("--every", o.every, "steps between P(t) rows")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  rolldem::KokkosSession kokkos(o.backend == "serial" ? 1 : o.threads);
  try {
#ifdef KOKKOS_ENABLE_OPENMP
    if (o.backend == "openmp")
      return run<Kokkos::OpenMP>(o);
#endif
#ifdef KOKKOS_ENABLE_CUDA
    if (o.backend == "cuda")
      return run<Kokkos::Cuda>(o);
#endif
    if (o.backend == "serial")
      return run<Kokkos::Serial>(o);
    std::fprintf(stderr, "bench_push: backend %s is not built in\n", o.backend.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_push: %s\n", e.what());
    return 1;
  }
}
