#include "backends_command.hpp"

#include "atomic_file.hpp"
#include "kernels/kokkos_session.hpp"
#include "kernels/simulation.hpp"
#include "parallel/launched_ranks.hpp"
#include "parallel/sub_domain_run.hpp"
#include "scene/scene.hpp"
#include "setup/push_scene.hpp"
#include "setup/simulation_config.hpp"

#include <Kokkos_Core.hpp>
#ifdef ROLLDEM_WITH_MPI
#include "parallel/mpi_context.hpp"
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

namespace rolldem {

namespace {

namespace fs = std::filesystem;

// Every backend here is a host backend (Simulation is instantiated for Serial and OpenMP,
// kernels/simulation_<backend>.cpp): they sum in the same order as Serial, so they must agree
// with it bit for bit.
struct Backend {
  std::string name;
  int threads;
  int ranks = 1; // > 1: Serial under mpirun, one sub-domain per rank
};
// Agreement of a decomposed run with Serial: the round-off of its other order of sums, grown by
// the dynamics (chaotic: the full push's 2,000 steps on 2 ranks end 2.5e-11 m apart,
// docs/results.md), far below what a wrong force does (one missed contact force of one step
// moves a sphere of the pack by ~1e-5 m within 1,000 steps): 1e-6 of a 1 mm radius.
constexpr double kRanksToleranceDx = 1e-9;

std::vector<Backend> built_backends(const std::vector<int>& threads) {
  std::vector<Backend> b = {{"serial", 1}};
#ifdef KOKKOS_ENABLE_OPENMP
  for (int t : threads)
    b.push_back({"openmp", t});
#else
  (void)threads;
#endif
#ifdef KOKKOS_ENABLE_CUDA
  b.push_back({"cuda", 1});
#endif
  return b;
}

// The saved pack of the scene's last save_pack stage in out/<scene name>/, or "".
std::string default_pack(const scene::Scene& s) {
  std::string name;
  for (const auto& st : s.stages)
    if (!st.save_pack.empty())
      name = st.save_pack;
  if (name.empty())
    return "";
  const std::string path = "out/" + s.name + "/" + name;
  return fs::exists(path) ? path : "";
}

bool has_push(const scene::Scene& s) {
  for (const auto& st : s.stages)
    if (!st.move_wall.empty())
      return true;
  return false;
}

// What a worker runs: the push from the pack, or the scene as it starts.
struct Work {
  scene::Scene scene;
  PushScene push;
  bool is_push = false;
  std::string what;
};

Work load_work(const BackendsCommand& c) {
  Work w;
  w.scene = scene::parse_scene_file(c.scene);
  const std::string pack = c.pack.empty() ? default_pack(w.scene) : c.pack;
  if (has_push(w.scene) && !pack.empty()) {
    const std::string variant =
        c.variant.empty() && !w.scene.variants.empty() ? w.scene.variants[0].name : c.variant;
    w.push = load_push(c.scene, pack, variant);
    w.is_push = true;
    w.what = "the push stage from " + pack + (variant.empty() ? "" : ", variant " + variant);
  } else {
    w.what = "the scene from its initial state";
  }
  return w;
}

template <class Exec>
int worker(const BackendsCommand& c, parallel::Communicator* comm = nullptr) {
  const Work w = load_work(c);
  const SimulationConfig config = simulation_config(w.is_push ? w.push.scene : w.scene);
  std::shared_ptr<parallel::SubDomainRun<Exec, DoublePrecision>> link;
  if (comm)
    link = std::make_shared<parallel::SubDomainRun<Exec, DoublePrecision>>(
        *comm, parallel::decompose(config, comm->size(),
                                   (w.is_push ? w.push.scene : w.scene).parallel.ranks_grid,
                                   config.skin_fraction));
  Simulation<Exec> sim(config, Exec(), link);
  if (w.is_push)
    start_push(sim, w.push);
  for (long s = 0; s < c.warmup; ++s)
    sim.step();
  Kokkos::fence();
  Kokkos::Timer timer;
  for (long s = 0; s < c.steps; ++s)
    sim.step();
  Kokkos::fence();
  // Several ranks: the slowest rank's time (they wait for each other anyway), and per rank its
  // load and its ghost updates' share of the timed steps (comm: the exchange with its waits).
  const double local_seconds = timer.seconds();
  const double seconds = link ? link->max_over_ranks(local_seconds) : local_seconds;
  if (link && comm) {
    const auto loads = link->loads(0);
    const double updates = std::max(1L, link->ghost_updates());
    const auto comm_ms = comm->all_rows(
        {1e3 * link->ghost_seconds() / updates, 8e-3 * link->ghost_doubles_sent() / updates}, 2);
    if (comm->rank() == 0)
      for (std::size_t r = 0; r < loads.size(); ++r)
        std::fprintf(stderr,
                     "rank %zu: %ld particles, %ld ghosts; ghost update %.4f ms per step, "
                     "%.1f kB sent per step\n",
                     r, loads[r].owned, loads[r].ghosts, comm_ms[2 * r], comm_ms[2 * r + 1]);
  }
  // The state by particle id: x, v, w (gathered on several ranks).
  const auto snapshot = sim.snapshot();
  if (comm && comm->rank() != 0)
    return 0;
  std::vector<double> out;
  for (const auto& p : snapshot)
    for (const auto* a : {&p.position, &p.velocity, &p.angular_velocity})
      out.insert(out.end(), a->begin(), a->end());
  std::ofstream f(c.state, std::ios::binary);
  f.write(reinterpret_cast<const char*>(out.data()),
          static_cast<std::streamsize>(out.size() * sizeof(double)));
  const int n = static_cast<int>(snapshot.size());
  std::printf("particles %d\nseconds %.17g\nns %.17g\n", n, seconds,
              1e9 * seconds / (static_cast<double>(c.steps) * n));
  std::printf("kernel %s\nwhat %s\n", sim.kernel_name().c_str(), w.what.c_str());
  return f ? 0 : 1;
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s)
    q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

struct Result {
  Backend backend;
  double ns = 0;
  int particles = 0;
  std::string kernel, what;
  std::vector<double> state;
  bool ok = false;
};

Result run_child(const std::string& self, const BackendsCommand& c, const Backend& b) {
  Result r;
  r.backend = b;
  const std::string state =
      (fs::path(c.out) / ("state_" + b.name + "_" + std::to_string(b.threads) + "_" +
                          std::to_string(b.ranks) + ".bin"))
          .string();
  std::ostringstream cmd;
  if (b.ranks > 1)
    cmd << quote(c.mpirun) << " -np " << b.ranks << " ";
  cmd << quote(self) << " bench backends-worker " << quote(c.scene) << " --backend " << b.name
      << " --worker-threads " << b.threads << " --steps " << c.steps << " --warmup " << c.warmup
      << " --state " << quote(state);
  if (!c.pack.empty())
    cmd << " --pack " << quote(c.pack);
  if (!c.variant.empty())
    cmd << " --variant " << quote(c.variant);
  FILE* pipe = popen(cmd.str().c_str(), "r");
  if (!pipe)
    return r;
  char line[1024];
  while (std::fgets(line, sizeof line, pipe)) {
    std::string l(line);
    if (!l.empty() && l.back() == '\n')
      l.pop_back();
    const auto sp = l.find(' ');
    const std::string key = l.substr(0, sp),
                      value = sp == std::string::npos ? "" : l.substr(sp + 1);
    if (key == "ns")
      r.ns = std::atof(value.c_str());
    else if (key == "particles")
      r.particles = std::atoi(value.c_str());
    else if (key == "kernel")
      r.kernel = value;
    else if (key == "what")
      r.what = value;
  }
  r.ok = pclose(pipe) == 0;
  std::ifstream f(state, std::ios::binary);
  r.state.resize(static_cast<size_t>(r.particles) * 9);
  f.read(reinterpret_cast<char*>(r.state.data()),
         static_cast<std::streamsize>(r.state.size() * sizeof(double)));
  r.ok = r.ok && static_cast<bool>(f);
  fs::remove(state);
  return r;
}

} // namespace

int run_backends_worker(int& argc, char**& argv, const BackendsCommand& c) {
#ifdef ROLLDEM_WITH_MPI
  std::unique_ptr<parallel::MpiSession> mpi; // before Kokkos: finalised after it
  std::unique_ptr<parallel::MpiCommunicator> comm;
  if (parallel::launched_ranks() > 1) {
    mpi = std::make_unique<parallel::MpiSession>(argc, argv);
    comm = std::make_unique<parallel::MpiCommunicator>();
  }
#else
  (void)argc;
  (void)argv;
#endif
  KokkosSession kokkos(c.worker_threads);
  try {
#ifdef ROLLDEM_WITH_MPI
    if (comm) {
      if (c.backend != "serial")
        throw std::runtime_error("bench backends-worker: several ranks run Serial only");
      return worker<Kokkos::Serial>(c, comm.get());
    }
#endif
    if (c.backend == "serial")
      return worker<Kokkos::Serial>(c);
#ifdef KOKKOS_ENABLE_OPENMP
    if (c.backend == "openmp")
      return worker<Kokkos::OpenMP>(c);
#endif
#ifdef KOKKOS_ENABLE_CUDA
    if (c.backend == "cuda")
      return worker<Kokkos::Cuda>(c);
#endif
    std::fprintf(stderr, "rolldem: backend %s is not built\n", c.backend.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rolldem: %s\n", e.what());
    return 1;
  }
}

int run_backends_command(const BackendsCommand& command, const std::string& self) {
  BackendsCommand c = command;
  if (c.threads.empty())
    for (int t = 1; t <= static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); ++t)
      c.threads.push_back(t);
  fs::create_directories(c.out);
  auto backends = built_backends(c.threads);
#ifndef ROLLDEM_WITH_MPI
  if (!c.ranks.empty()) {
    std::fprintf(stderr, "rolldem: --ranks: this rolldem is built without MPI (ROLLDEM_MPI=OFF)\n");
    return 2;
  }
#endif
  for (int r : c.ranks)
    backends.push_back({"serial", 1, r});
  std::vector<Result> res;
  for (const auto& b : backends) {
    std::fflush(stdout);
    res.push_back(run_child(self, c, b));
    if (!res.back().ok) {
      std::fprintf(stderr, "rolldem: %s with %d thread(s) on %d rank(s) failed\n", b.name.c_str(),
                   b.threads, b.ranks);
      return 1;
    }
  }
  const Result& ref = res.front();
  std::printf("rolldem bench backends: %s: %s, %d particles, %ld steps after %ld warm-up, kernel "
              "%s\n\n",
              c.scene.c_str(), ref.what.c_str(), ref.particles, c.steps, c.warmup,
              ref.kernel.c_str());
  std::printf("%-8s %7s %5s %18s %9s %14s %14s %16s  %s\n", "backend", "threads", "ranks",
              "ns/particle-step", "speed-up", "max |dx| [m]", "max |dv| [m/s]", "max |dw| [rad/s]",
              "agrees with Serial");
  std::ostringstream csv;
  csv << "backend,threads,ranks,ns_per_particle_step,speedup,max_dx,max_dv,max_dw,tolerance_dx,"
         "agrees\n";
  int rc = 0;
  for (const auto& r : res) {
    // The same particles, every value compared: a state of another size never agrees.
    double d[3] = {0, 0, 0};
    const bool same_size =
        r.particles == ref.particles && r.state.size() == ref.state.size() && !ref.state.empty();
    for (size_t k = 0; same_size && k < r.state.size(); ++k) {
      double& m = d[(k % 9) / 3];
      const double diff = std::fabs(r.state[k] - ref.state[k]);
      m = std::isnan(diff) ? HUGE_VAL : std::max(m, diff);
    }
    const bool ranks = r.backend.ranks > 1;
    const double tolerance = ranks ? kRanksToleranceDx : 0.0;
    const bool agrees =
        same_size && (ranks ? d[0] <= tolerance : d[0] == 0 && d[1] == 0 && d[2] == 0);
    rc |= agrees ? 0 : 1;
    std::printf("%-8s %7d %5d %18.1f %9.2f %14.3g %14.3g %16.3g  %s\n", r.backend.name.c_str(),
                r.backend.threads, r.backend.ranks, r.ns, ref.ns / r.ns, d[0], d[1], d[2],
                !agrees ? (same_size ? "NO" : "NO (another particle count)")
                : ranks ? "yes (round-off: |dx| <= 1e-9 m)"
                        : "yes (bit for bit)");
    csv << r.backend.name << ',' << r.backend.threads << ',' << r.backend.ranks << ',' << r.ns
        << ',' << ref.ns / r.ns << ',' << d[0] << ',' << d[1] << ',' << d[2] << ',' << tolerance
        << ',' << (agrees ? 1 : 0) << '\n';
  }
  const std::string path = (fs::path(c.out) / "backends.csv").string();
  write_file_atomic(path, csv.str());
  std::printf("\nwrote %s\n", path.c_str());
  return rc;
}

} // namespace rolldem
