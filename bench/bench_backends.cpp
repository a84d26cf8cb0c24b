// bench_backends: one scene on every Kokkos backend this binary was built with, each in its own
// process (a Kokkos thread count is fixed per process): Serial, OpenMP with 1 and 2 threads, and
// CUDA/HIP when the linked Kokkos has them. Checks each backend's state after the run against
// Serial, and prints speed and a per-phase time breakdown.
//
//   bench_backends SCENE PACK [--variant psi30] [--steps 1000] [--warmup 100]
//                  [--small-x 0.02] [--small-steps 5000] [--no-render]
//
// Two scenes: "push", the scene's wall-pushing stage from the settled pack (bench/push_scene.hpp),
// and "small", the same physics on the slice x <= small-x of the pack (the wall moved there).
// Breakdown per backend, in ns per particle-step:
//   integrate, neighbour build, contact forces    Simulation's fenced per-phase profile
//   one build         a forced rebuild (ns per particle per build), and of it the contact
//                     search (cell binning: the engine's region rolldem::cell_list)
//   rolling moments   forces with the variant's rolling resistance minus forces without it
//                     (same pack, same steps)
//   walls             forces with the scene's walls minus forces with none
//   output            a recording step + kinetic_energy() + wall_loads() minus a plain step
//   render            one frame of render::Renderer (field kernel + GL draw + read-back), in ms,
//                     and its PNG write
// The phases are also Kokkos profiling regions ("rolldem::bench::*"), so external Kokkos tools
// (KOKKOS_PROFILE_LIBRARY) see them next to the engine's named kernels and regions.
//
// Agreement: after the timed steps each backend writes x, v, omega by particle id; the parent
// reports the largest difference from Serial. Serial and OpenMP are designed to agree bit for bit
// (tolerance 0); device backends (GPUs) sum in the same order but their compilers may contract
// multiply-adds differently: tolerance 1e-9 m in x.
#include "bench/cpu_time.hpp"
#include "bench/kokkos_counters.hpp"
#include "kernels/kokkos_session.hpp"
#include "render/renderer.hpp"
#include "render/simulation_frame.hpp"
#include "setup/push_scene.hpp"
#include "setup/simulation_config.hpp"

#include <CLI/CLI.hpp>
#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

using namespace rolldem;

struct Options {
  std::string scene, pack, variant = "psi30";
  long steps = 1000, warmup = 100, small_steps = 5000;
  double small_x = 0.02;
  bool render = true;
  // Worker (child process) settings.
  bool worker = false;
  std::string backend = "serial", kind = "push", state;
  int threads = 1;
};

struct Backend {
  std::string name;
  int threads; // 0 = the backend's default
};

std::vector<Backend> built_backends() {
  std::vector<Backend> b = {{"serial", 1}};
#ifdef KOKKOS_ENABLE_OPENMP
  b.push_back({"openmp", 1});
  b.push_back({"openmp", 2});
#endif
#ifdef KOKKOS_ENABLE_CUDA
  b.push_back({"cuda", 0});
#endif
#ifdef KOKKOS_ENABLE_HIP
  b.push_back({"hip", 0});
#endif
  return b;
}

// ---------------------------------------------------------------- worker (one backend)

struct Timed {
  double seconds = 0;
  double cpu = 0; // process CPU time, all threads
  StepProfile profile;
};

template <class Exec>
Timed run_steps(Simulation<Exec>& sim, long warmup, long steps, const char* region) {
  for (long s = 0; s < warmup; ++s)
    sim.step(false);
  sim.set_profiling(true);
  sim.reset_profile();
  Kokkos::fence();
  Kokkos::Profiling::pushRegion(region);
  const double cpu0 = bench::process_cpu_seconds();
  Kokkos::Timer timer;
  for (long s = 0; s < steps; ++s)
    sim.step(false);
  Kokkos::fence();
  Timed t{timer.seconds(), bench::process_cpu_seconds() - cpu0, sim.profile()};
  Kokkos::Profiling::popRegion();
  sim.set_profiling(false);
  return t;
}

template <class Exec>
void write_state(const Simulation<Exec>& sim, const std::string& path) {
  const auto& p = sim.particles();
  auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.x);
  auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.v);
  auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.omega);
  auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.id);
  std::vector<double> out(static_cast<size_t>(p.n) * 9);
  for (int i = 0; i < p.n; ++i)
    for (int d = 0; d < 3; ++d) {
      out[id(i) * 9 + d] = x(i, d);
      out[id(i) * 9 + 3 + d] = v(i, d);
      out[id(i) * 9 + 6 + d] = w(i, d);
    }
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(out.data()),
          static_cast<std::streamsize>(out.size() * sizeof(double)));
}

template <class Exec>
int worker(const Options& o) {
  PushScene ps = load_push(o.scene, o.pack, o.variant);
  if (o.kind == "small")
    slice_push(ps, o.small_x);
  const long steps = o.kind == "small" ? o.small_steps : o.steps;
  const double per = 1e9 / (static_cast<double>(steps) * ps.scene.particles.size());
  auto out = [](const char* key, double v) { std::printf("%s %.17g\n", key, v); };

  // Sees the profiling regions through the Kokkos Tools interface, as an external tool would.
  bench::KokkosCounters tool;
  // The run every backend is compared on.
  Simulation<Exec> sim(simulation_config(ps.scene));
  start_push(sim, ps);
  const Timed full = run_steps(sim, o.warmup, steps, "rolldem::bench::steps");
  write_state(sim, o.state);
  out("particles", sim.n());
  out("steps", static_cast<double>(steps));
  out("total", full.seconds * per);
  out("cpu", full.cpu * per);
  out("integrate", full.profile.integrate * per);
  out("neighbor", full.profile.neighbor * per);
  out("forces", full.profile.forces * per);
  out("builds", static_cast<double>(full.profile.builds));
  std::printf("kernel %s\n", sim.kernel_name().c_str());

  // One neighbour-list build, forced three times (a timed run may hold none: the list lasts
  // until some sphere has moved half the skin): its total, and of it the contact search (cell
  // binning, region rolldem::cell_list), per particle.
  {
    double r_min = 1e300;
    for (const auto& p : ps.scene.particles)
      r_min = std::min(r_min, p.radius);
    const double fraction = sim.neighbors().skin / r_min;
    auto region = [&](const char* name) {
      const auto& m = tool.counts().region_seconds;
      const auto it = m.find(name);
      return it == m.end() ? 0.0 : it->second;
    };
    const double search0 = region("rolldem::cell_list");
    sim.set_profiling(true);
    sim.reset_profile();
    for (int k = 0; k < 3; ++k) {
      sim.set_skin_fraction(fraction); // same skin; forces a rebuild at the next step
      sim.step(false);
    }
    sim.set_profiling(false);
    const double per_build = 1e9 / (3.0 * sim.n());
    out("build_ns", sim.profile().neighbor * per_build);
    out("search_ns", (region("rolldem::cell_list") - search0) * per_build);
  }

  // Output: recording steps (+ kinetic energy + wall loads) against plain steps, interleaved.
  {
    const long m = std::max(20L, steps / 10);
    double plain = 0, record = 0;
    Kokkos::Profiling::pushRegion("rolldem::bench::output");
    for (long s = 0; s < m; ++s) {
      Kokkos::fence();
      Kokkos::Timer t;
      sim.step(false);
      Kokkos::fence();
      plain += t.seconds();
      t.reset();
      sim.step(true);
      volatile double ke = sim.kinetic_energy();
      const auto loads = sim.wall_loads();
      (void)ke;
      (void)loads;
      Kokkos::fence();
      record += t.seconds();
    }
    Kokkos::Profiling::popRegion();
    out("output", (record - plain) / m * 1e9 / sim.n());
  }

  // Rendering one frame of the current state (the push scene only: the small one's tall, thin
  // view would be a different image size).
  if (o.render && o.kind == "push") {
    const render::RenderSettings settings = ps.scene.render.settings;
    std::array<double, 3> lo, hi;
    render::frame_box(sim, lo, hi);
    render::Renderer r(settings, lo, hi, render::wall_planes(sim));
    const std::string png = "/tmp/bench_backends_" + std::to_string(getpid()) + ".png";
    render::write_png(png, r.render_frame(sim.particles(), sim.time())); // warm-up (shaders)
    double frame = 1e300, write = 1e300;
    Kokkos::Profiling::pushRegion("rolldem::bench::render");
    for (int k = 0; k < 3; ++k) {
      Kokkos::Timer t;
      const auto& image = r.render_frame(sim.particles(), sim.time());
      frame = std::min(frame, t.seconds());
      t.reset();
      render::write_png(png, image);
      write = std::min(write, t.seconds());
    }
    Kokkos::Profiling::popRegion();
    std::remove(png.c_str());
    out("render_ms", frame * 1e3);
    out("png_ms", write * 1e3);
  }

  // Rolling moments: the same pack and steps without the variant's rolling resistance.
  if (sim.features().cdt || sim.features().epsd) {
    ContactTable no_rolling = ps.table;
    for (auto& p : no_rolling.pairs) {
      p.mu_r = 0;
      p.rolling = RollingModel::None;
    }
    Simulation<Exec> s2(simulation_config(ps.scene));
    start_push(s2, ps, no_rolling);
    const Timed t = run_steps(s2, o.warmup, steps, "rolldem::bench::steps_no_rolling");
    out("rolling", (full.profile.forces - t.profile.forces) * per);
  }

  // Walls: the same pack and steps with no walls at all.
  {
    PushScene bare = ps;
    bare.scene.walls.clear();
    bare.wall = -1;
    Simulation<Exec> s3(simulation_config(bare.scene));
    start_push(s3, bare);
    const Timed t = run_steps(s3, o.warmup, steps, "rolldem::bench::steps_no_walls");
    out("walls", (full.profile.forces - t.profile.forces) * per);
  }
  for (const auto& [name, seconds] : tool.counts().region_seconds)
    std::printf("region %.6f %ld %s\n", seconds, tool.counts().region_calls.at(name), name.c_str());
  return 0;
}

int run_worker(const Options& o) {
  KokkosSession kokkos(o.threads);
  try {
    if (o.backend == "serial")
      return worker<Kokkos::Serial>(o);
#ifdef KOKKOS_ENABLE_OPENMP
    if (o.backend == "openmp")
      return worker<Kokkos::OpenMP>(o);
#endif
#ifdef KOKKOS_ENABLE_CUDA
    if (o.backend == "cuda")
      return worker<Kokkos::Cuda>(o);
#endif
#ifdef KOKKOS_ENABLE_HIP
    if (o.backend == "hip")
      return worker<Kokkos::Experimental::HIP>(o);
#endif
    std::fprintf(stderr, "bench_backends: backend %s is not built\n", o.backend.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_backends: %s\n", e.what());
    return 1;
  }
}

// ---------------------------------------------------------------- parent (all backends)

struct Result {
  Backend backend;
  std::map<std::string, double> v;
  std::vector<std::string> regions; // "seconds calls name" as the tool saw them
  std::string kernel;
  std::vector<double> state;
  bool ok = false;
};

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s)
    q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

Result run_child(const std::string& self, const Options& o, const std::string& kind,
                 const Backend& b) {
  Result r;
  r.backend = b;
  const std::string state = "/tmp/bench_backends_state_" + std::to_string(getpid()) + ".bin";
  std::ostringstream cmd;
  cmd << quote(self) << " " << quote(o.scene) << " " << quote(o.pack) << " --variant "
      << quote(o.variant) << " --steps " << o.steps << " --warmup " << o.warmup << " --small-steps "
      << o.small_steps << " --small-x " << o.small_x << (o.render ? "" : " --no-render")
      << " --worker --kind " << kind << " --backend " << b.name << " --threads " << b.threads
      << " --state " << quote(state);
  FILE* pipe = popen(cmd.str().c_str(), "r");
  if (!pipe)
    return r;
  char line[512];
  while (std::fgets(line, sizeof line, pipe)) {
    char key[64], rest[400];
    if (std::sscanf(line, "%63s %399[^\n]", key, rest) != 2)
      continue;
    if (std::string(key) == "kernel")
      r.kernel = rest;
    else if (std::string(key) == "region")
      r.regions.push_back(rest);
    else
      r.v[key] = std::atof(rest);
  }
  r.ok = pclose(pipe) == 0;
  std::ifstream f(state, std::ios::binary);
  const size_t n = static_cast<size_t>(r.v["particles"]) * 9;
  r.state.resize(n);
  f.read(reinterpret_cast<char*>(r.state.data()), static_cast<std::streamsize>(n * sizeof(double)));
  if (!f)
    r.ok = false;
  std::remove(state.c_str());
  return r;
}

std::string label(const Backend& b) {
  return b.name + (b.threads > 0 ? "-" + std::to_string(b.threads) : std::string());
}

int run_parent(const Options& o, const std::string& self) {
  const auto backends = built_backends();
  std::printf("bench_backends: %s from %s, variant %s; backends:", o.scene.c_str(), o.pack.c_str(),
              o.variant.c_str());
  for (const auto& b : backends)
    std::printf(" %s", label(b).c_str());
  std::printf("\n");
  int rc = 0;
  for (const std::string& kind : std::vector<std::string>{"push", "small"}) {
    std::vector<Result> res;
    for (const auto& b : backends) {
      std::fflush(stdout);
      res.push_back(run_child(self, o, kind, b));
      if (!res.back().ok) {
        std::fprintf(stderr, "bench_backends: %s on %s failed\n", kind.c_str(), label(b).c_str());
        rc = 1;
      }
    }
    const Result& ref = res.front();
    std::printf("\n%s: %.0f particles, %.0f steps after %ld warm-up, kernel %s\n", kind.c_str(),
                ref.v.at("particles"), ref.v.at("steps"), o.warmup, ref.kernel.c_str());
    std::printf(
        "| backend | threads | ns/particle-step | speed-up vs Serial | CPU ns/particle-step (all "
        "threads) | max abs(dx) [m] | max abs(dv) [m/s] | max abs(dw) [rad/s] | agrees |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    for (const auto& r : res) {
      if (!r.ok)
        continue;
      double dx = 0, dv = 0, dw = 0;
      for (size_t k = 0; k < r.state.size() && k < ref.state.size(); ++k) {
        const double d = std::abs(r.state[k] - ref.state[k]);
        double& m = (k % 9) < 3 ? dx : (k % 9) < 6 ? dv : dw;
        m = std::max(m, d);
      }
      const bool host = r.backend.name == "serial" || r.backend.name == "openmp";
      const bool agrees = host ? (dx == 0 && dv == 0 && dw == 0) : dx <= 1e-9;
      if (!agrees)
        rc = 1;
      std::printf("| %s | %d | %.1f | %.2f | %.1f | %.3g | %.3g | %.3g | %s |\n",
                  r.backend.name.c_str(), r.backend.threads, r.v.at("total"),
                  ref.v.at("total") / r.v.at("total"), r.v.at("cpu"), dx, dv, dw,
                  agrees ? (host ? "yes (bitwise)" : "yes (<= 1e-9 m)") : "NO");
    }
    std::printf("\nper phase, ns/particle-step (render: ms/frame)\n");
    std::printf("| backend | integrate | neighbour build (builds) | contact forces | of which "
                "rolling | of which walls | output step extra | one build [ns/particle] | of which "
                "contact search | render frame | PNG write |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const auto& r : res) {
      if (!r.ok)
        continue;
      auto get = [&](const char* k) {
        auto it = r.v.find(k);
        return it == r.v.end() ? NAN : it->second;
      };
      std::printf(
          "| %s | %.1f | %.1f (%.0f) | %.1f | %.1f | %.1f | %.1f | %.0f | %.0f | %.0f | %.0f |\n",
          label(r.backend).c_str(), get("integrate"), get("neighbor"), get("builds"), get("forces"),
          get("rolling"), get("walls"), get("output"), get("build_ns"), get("search_ns"),
          get("render_ms"), get("png_ms"));
    }
    std::printf("\nKokkos profiling regions seen through the Tools interface (%s, whole worker):\n",
                label(ref.backend).c_str());
    for (const auto& line : ref.regions) {
      double sec = 0;
      long calls = 0;
      char name[300];
      if (std::sscanf(line.c_str(), "%lf %ld %299[^\n]", &sec, &calls, name) == 3)
        std::printf("  %-36s %6ld calls %9.3f s\n", name, calls, sec);
    }
  }
  return rc;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"every built backend on one scene: speed, agreement with Serial, per-phase times"};
  Options o;
  app.add_option("scene", o.scene)->required()->check(CLI::ExistingFile);
  app.add_option("pack", o.pack)->required()->check(CLI::ExistingFile);
  app.add_option("--variant", o.variant);
  app.add_option("--steps", o.steps, "timed steps of the push scene");
  app.add_option("--warmup", o.warmup);
  app.add_option("--small-x", o.small_x, "the small scene keeps spheres with x + r <= this [m]");
  app.add_option("--small-steps", o.small_steps, "timed steps of the small scene");
  app.add_flag("!--no-render", o.render, "skip the render timing");
  app.add_flag("--worker", o.worker)->group(""); // internal: one backend in this process
  app.add_option("--kind", o.kind)->group("");
  app.add_option("--backend", o.backend)->group("");
  app.add_option("--threads", o.threads)->group("");
  app.add_option("--state", o.state)->group("");
  CLI11_PARSE(app, argc, argv);
  if (o.worker)
    return run_worker(o);
  char self[4096];
  const ssize_t len = readlink("/proc/self/exe", self, sizeof self - 1);
  if (len <= 0) {
    std::fprintf(stderr, "bench_backends: cannot find its own executable\n");
    return 1;
  }
  self[len] = 0;
  return run_parent(o, self);
}
