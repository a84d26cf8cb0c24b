// bench_skip: measures that a scene pays only for what it uses (issue 5, part 4). Each ratio
// compares two simulations started from the same settled pack, stepped in alternating chunks
// (so a change in machine load hits both alike), on the contact-force phase of the fenced
// per-phase profile:
//   (a) the frictionless packing kernel (friction off, rolling none, walls fixed) against the
//       push's full kernel (friction, CDT rolling, moving wall)
//   (b) psi = 0 (rolling none) against the CDT instantiation forced through with tan psi = 1e-12
//       (the dispatch picks CDT only for tan psi > 0; the moment is then ~1e-12 of the normal
//       one, so the state is the same), and against psi = 30 deg
//   (c) the scene's walls against the same plus 10 walls no sphere touches (1 m away)
//   (d) a step that writes nothing against a recording step + kinetic energy + wall loads (what
//       an output row needs); the Kokkos Tools callbacks count what each launches and copies
//   (e) the pack periodic along x and y (its four side walls removed, the box between them
//       wrapping) against the walled pack: the per-slot images, the wrap and the cells that tile
//       the box against four wall contacts (issue 34's target: within 5 %)
//
//   bench_skip SCENE PACK [--steps 400] [--chunk 50] [--warmup 50] [--backend serial|openmp]
//              [--threads N]
#include "bench/cpu_time.hpp"
#include "bench/kokkos_counters.hpp"
#include "kernels/kokkos_session.hpp"
#include "setup/push_scene.hpp"
#include "setup/simulation_config.hpp"

#include <CLI/CLI.hpp>
#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace {

using namespace rolldem;

struct Options {
  std::string scene, pack, backend = "serial";
  long steps = 400, chunk = 50, warmup = 50;
  int threads = 1;
};

template <class Exec>
struct Case {
  std::string label;
  std::unique_ptr<Simulation<Exec>> sim;
};

struct Cost {
  double forces = 0; // contact-force phase, wall time (fenced profile) [ns/particle-step]
  double cpu = 0;    // whole step, process CPU time [ns/particle-step]
};

// Steps both simulations in alternating chunks; returns the cost of each.
template <class Exec>
std::pair<Cost, Cost> costs(Case<Exec>& a, Case<Exec>& b, const Options& o) {
  Case<Exec>* both[2] = {&a, &b};
  double cpu[2] = {0, 0};
  for (auto* c : both) {
    for (long s = 0; s < o.warmup; ++s)
      c->sim->step(false);
    c->sim->set_profiling(true);
    c->sim->reset_profile();
  }
  for (long done = 0; done < o.steps; done += o.chunk)
    for (int k = 0; k < 2; ++k) {
      const double t0 = bench::process_cpu_seconds();
      for (long s = 0; s < o.chunk; ++s)
        both[k]->sim->step(false);
      cpu[k] += bench::process_cpu_seconds() - t0;
    }
  Cost out[2];
  for (int k = 0; k < 2; ++k) {
    const auto& sim = *both[k]->sim;
    const double per = 1e9 / (static_cast<double>(sim.profile().steps) * sim.n());
    out[k] = {sim.profile().forces * per, cpu[k] * per};
    std::printf("    %-36s forces %7.1f  step CPU %7.1f ns/particle-step  %s\n",
                both[k]->label.c_str(), out[k].forces, out[k].cpu, sim.kernel_name().c_str());
  }
  return {out[0], out[1]};
}

void print_ratio(const char* what, const Cost& num, const Cost& den) {
  std::printf("  ratio %s = %.3f (contact forces, wall) / %.3f (whole step, CPU)\n", what,
              num.forces / den.forces, num.cpu / den.cpu);
}

template <class Exec>
Case<Exec> make(const std::string& label, const PushScene& ps, const ContactTable& table,
                bool moving) {
  Case<Exec> c{label, std::make_unique<Simulation<Exec>>(simulation_config(ps.scene))};
  c.sim->set_contact_table(table);
  c.sim->set_dt(ps.dt);
  if (moving && ps.wall >= 0)
    c.sim->set_wall_velocity(ps.wall, ps.wall_velocity);
  return c;
}

void print_counts(const char* what, const bench::KokkosCounts& c, long steps) {
  std::printf("    %s: %.1f kernel launches/step, %.2f deep copies/step (%.0f bytes/step):", what,
              static_cast<double>(c.launches()) / steps, static_cast<double>(c.deep_copies) / steps,
              static_cast<double>(c.deep_copy_bytes) / steps);
  for (const auto& [name, n] : c.kernels)
    std::printf(" %s x%.2g", name.c_str(), static_cast<double>(n) / steps);
  std::printf("\n");
}

template <class Exec>
int run(const Options& o) {
  const PushScene p30 = load_push(o.scene, o.pack, "psi30");
  const PushScene p0 = load_push(o.scene, o.pack, "psi0");
  std::printf(
      "bench_skip: %s, %zu spheres, %s threads=%d, %ld steps in chunks of %ld after %ld warm-up\n",
      o.scene.c_str(), p30.scene.particles.size(), o.backend.c_str(), o.threads, o.steps, o.chunk,
      o.warmup);

  std::printf("(a) frictionless packing kernel vs the full push kernel\n");
  {
    ContactTable frictionless = p30.table;
    for (auto& p : frictionless.pairs) {
      p.mu = 0;
      p.mu_r = 0;
      p.rolling = RollingModel::None;
    }
    auto a = make<Exec>("packing (frictionless, fixed walls)", p30, frictionless, false);
    auto b = make<Exec>("push psi=30 (friction, CDT, moving)", p30, p30.table, true);
    const auto [ta, tb] = costs(a, b, o);
    print_ratio("full / packing", tb, ta);
  }

  std::printf("(b) psi = 0 runs no rolling code\n");
  {
    ContactTable forced = p0.table;
    for (size_t k = 0; k < forced.pairs.size(); ++k)
      if (p30.table.pairs[k].rolling == RollingModel::Cdt) {
        forced.pairs[k].mu_r = 1e-12;
        forced.pairs[k].rolling = RollingModel::Cdt;
      }
    auto a = make<Exec>("psi=0 (rolling none)", p0, p0.table, true);
    auto b = make<Exec>("psi=0 through CDT (tan psi=1e-12)", p0, forced, true);
    const auto [ta, tb] = costs(a, b, o);
    print_ratio("CDT-at-zero / none", tb, ta);
    auto c = make<Exec>("psi=0 (rolling none)", p0, p0.table, true);
    auto d = make<Exec>("psi=30 (CDT)", p30, p30.table, true);
    const auto [tc, td] = costs(c, d, o);
    print_ratio("psi=30 / psi=0", td, tc);
  }

  std::printf("(c) walls no sphere touches cost a bound check\n");
  {
    PushScene far = p30;
    const double s = 1 / std::sqrt(2.0);
    const scene::Vec3d normals[10] = {{0, 0, 1},  {0, 0, -1}, {1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                      {0, -1, 0}, {s, s, 0},  {-s, 0, s}, {0, s, -s}, {s, -s, 0}};
    for (int k = 0; k < 10; ++k) {
      scene::Wall w;
      w.name = "far" + std::to_string(k);
      w.material = p30.scene.walls.front().material;
      w.normal = normals[k];
      // 1 m behind the pack's centre along the normal: every sphere is >= 0.8 m in front of it.
      for (int d = 0; d < 3; ++d)
        w.point[d] = (d == 0 ? 0.1 : d == 1 ? 0.005 : 0.05) - 1.0 * normals[k][d];
      far.scene.walls.push_back(w);
    }
    auto a = make<Exec>("5 walls", p30, p30.table, true);
    auto b = make<Exec>("5 walls + 10 untouched", far, p30.table, true);
    const auto [ta, tb] = costs(a, b, o);
    print_ratio("15 / 5 walls", tb, ta);
    std::printf("  per untouched wall: %.2f ns/particle-step (forces, wall) / %.2f (step, CPU)\n",
                (tb.forces - ta.forces) / 10, (tb.cpu - ta.cpu) / 10);
  }

  std::printf("(d) steps that write nothing do no output work and no copies\n");
  {
    Simulation<Exec> sim(simulation_config(p30.scene));
    start_push(sim, p30);
    for (long s = 0; s < o.warmup; ++s)
      sim.step(false);
    double plain = 0, record = 0, plain_cpu = 0, record_cpu = 0;
    bench::KokkosCounts plain_counts, record_counts;
    {
      bench::KokkosCounters counters;
      for (long s = 0; s < o.steps; ++s) {
        Kokkos::fence();
        counters.reset();
        double c0 = bench::process_cpu_seconds();
        Kokkos::Timer t;
        sim.step(false);
        Kokkos::fence();
        plain += t.seconds();
        plain_cpu += bench::process_cpu_seconds() - c0;
        plain_counts.add_launches_and_copies(counters.counts());
        counters.reset();
        c0 = bench::process_cpu_seconds();
        t.reset();
        sim.step(true);
        volatile double ke = sim.kinetic_energy();
        (void)ke;
        const auto loads = sim.wall_loads();
        (void)loads;
        Kokkos::fence();
        record += t.seconds();
        record_cpu += bench::process_cpu_seconds() - c0;
        record_counts.add_launches_and_copies(counters.counts());
      }
    }
    const double per = 1e9 / (static_cast<double>(o.steps) * sim.n());
    std::printf("    plain step      %8.1f ns/particle-step (wall), %8.1f (CPU)\n"
                "    recording step  %8.1f ns/particle-step (wall), %8.1f (CPU) (+ kinetic energy "
                "+ wall loads)\n",
                plain * per, plain_cpu * per, record * per, record_cpu * per);
    print_counts("plain", plain_counts, o.steps);
    print_counts("recording", record_counts, o.steps);
    std::printf("  ratio recording / plain = %.3f (wall) / %.3f (CPU)\n", record / plain,
                record_cpu / plain_cpu);
  }
  std::printf("(e) periodic x, y instead of the four side walls\n");
  {
    PushScene periodic = p30;
    scene::Scene& sc = periodic.scene;
    scene::Vec3d lo{0, 0, 0}, hi{0, 0, 0};
    std::vector<scene::Wall> kept;
    for (const auto& w : sc.walls) {
      int axis = -1;
      for (int d = 0; d < 2; ++d)
        if (std::fabs(std::fabs(w.normal[d]) - 1) < 1e-12)
          axis = d;
      if (axis < 0) {
        kept.push_back(w);
        continue;
      }
      (w.normal[axis] > 0 ? lo : hi)[axis] = w.point[axis];
    }
    double z_lo = 1e300, z_hi = -1e300;
    for (const auto& q : sc.particles) {
      z_lo = std::min(z_lo, q.position[2]);
      z_hi = std::max(z_hi, q.position[2]);
    }
    lo[2] = z_lo - 1, hi[2] = z_hi + 1;
    sc.walls = kept;
    sc.simulation.periodic = {true, true, false};
    sc.simulation.domain_min = lo;
    sc.simulation.domain_max = hi;
    for (auto& q : sc.particles) // centres on a face (a wall's contact) into [lo, hi)
      for (int d = 0; d < 2; ++d)
        if (q.position[d] >= hi[d])
          q.position[d] -= hi[d] - lo[d];
    periodic.wall = -1;
    auto a = make<Exec>("walled (5 walls, fixed)", p30, p30.table, false);
    auto b = make<Exec>("periodic x, y (floor only)", periodic, p30.table, false);
    std::printf("    box %.4g x %.4g m periodic, %zu walls kept\n", hi[0] - lo[0], hi[1] - lo[1],
                kept.size());
    const auto [ta, tb] = costs(a, b, o);
    print_ratio("periodic / walled", tb, ta);
  }
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"what a scene does not use costs nothing: measured ratios"};
  Options o;
  app.add_option("scene", o.scene)->required()->check(CLI::ExistingFile);
  app.add_option("pack", o.pack)->required()->check(CLI::ExistingFile);
  app.add_option("--steps", o.steps, "profiled steps per case");
  app.add_option("--chunk", o.chunk, "steps per turn when two cases alternate")
      ->check(CLI::PositiveNumber);
  app.add_option("--warmup", o.warmup);
  app.add_option("--backend", o.backend);
  app.add_option("--threads", o.threads);
  CLI11_PARSE(app, argc, argv);
  KokkosSession kokkos(o.backend == "serial" ? 1 : o.threads);
  try {
#ifdef KOKKOS_ENABLE_OPENMP
    if (o.backend == "openmp")
      return run<Kokkos::OpenMP>(o);
#endif
    return run<Kokkos::Serial>(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_skip: %s\n", e.what());
    return 1;
  }
}
