#include "run_driver.hpp"

#include "atomic_file.hpp"
#include "kernels/simulation.hpp"
#include "series_writer.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <unistd.h>

namespace rolldem {
namespace {

// Reads one particle's field for a probe column (one element copied, any memory space).
template <class View>
double element(const View& v, int i, int d) {
  auto one = Kokkos::subview(v, i, d);
  typename decltype(one)::HostMirror h = Kokkos::create_mirror_view(one);
  Kokkos::deep_copy(h, one);
  return h();
}

struct ProbeColumn {
  int particle;
  char quantity;  // 'x' position, 'v' velocity, 'w' angular velocity, 'f' force
  int component;
};

ProbeColumn parse_probe_field(int particle, const std::string& field) {
  const int comp = field.back() - 'x';
  return {particle, field.size() == 1 ? 'x' : field[0], comp};
}

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

}  // namespace

template <class ExecSpace>
RunSummary run_scene(const scene::Scene& scene, const RunOptions& options) {
  namespace fs = std::filesystem;
  fs::create_directories(options.out_dir);
  Simulation<ExecSpace> sim(scene);
  const auto& p = sim.particles();

  std::fprintf(stderr, "rolldem: scene %s, %d particles, backend %s, %d thread(s)\n",
               scene.name.c_str(), sim.n(), options.backend.c_str(), options.threads);
  std::fprintf(stderr, "rolldem: dt = %.4g s (%.3f x Rayleigh time %.4g s), kernel %s\n", sim.dt(),
               sim.dt() / sim.rayleigh_dt(), sim.rayleigh_dt(), sim.kernel_name().c_str());

  // Columns: t, kinetic energy, per-wall loads, then probe columns.
  std::vector<std::string> cols = {"t", "kinetic_energy"};
  for (const auto& w : scene.walls)
    for (const char* q : {"fx", "fy", "fz", "hc", "contacts"}) cols.push_back(w.name + "." + q);
  std::map<std::string, int> index_of;
  for (size_t i = 0; i < scene.particles.size(); ++i)
    if (!scene.particles[i].name.empty()) index_of[scene.particles[i].name] = static_cast<int>(i);
  std::vector<ProbeColumn> probes;
  for (const auto& pr : scene.probes)
    for (const auto& f : pr.fields) {
      cols.push_back(pr.name + "." + f);
      probes.push_back(parse_probe_field(index_of.at(pr.particle), f));
    }
  SeriesWriter series(options.out_dir + "/series.csv", cols);

  auto write_row = [&]() {
    std::vector<double> row = {sim.time(), sim.kinetic_energy()};
    const auto loads = sim.wall_loads();
    for (const auto& l : loads) {
      row.insert(row.end(), {l.force.x, l.force.y, l.force.z, l.max_contact_z,
                             static_cast<double>(l.contacts)});
    }
    for (const auto& pc : probes) {
      switch (pc.quantity) {
      case 'v': row.push_back(element(p.v, pc.particle, pc.component)); break;
      case 'w': row.push_back(element(p.omega, pc.particle, pc.component)); break;
      case 'f': row.push_back(element(p.force, pc.particle, pc.component)); break;
      default: row.push_back(element(p.x, pc.particle, pc.component)); break;
      }
    }
    series.write_row(row);
  };

  const double duration = scene.simulation.duration;
  const double every = scene.output.every;
  const long total_steps = static_cast<long>(std::ceil(duration / sim.dt() - 1e-9));
  // Output at the first step whose time reaches each multiple of `every`.
  long next_output_step = 0;
  int output_index = 0;
  auto step_of_output = [&](int k) {
    return static_cast<long>(std::ceil(k * every / sim.dt() - 1e-9));
  };
  write_row();  // t = 0: the constructor computed forces and loads of the initial state
  output_index = 1;
  next_output_step = step_of_output(output_index);

  const bool tty = isatty(STDERR_FILENO);
  const auto t0 = std::chrono::steady_clock::now();
  auto last_progress = t0;
  while (sim.steps() < total_steps) {
    const bool out = sim.steps() + 1 >= next_output_step;
    sim.step(out);
    if (out) {
      write_row();
      next_output_step = std::max(step_of_output(++output_index), sim.steps() + 1);
    }
    if (options.progress) {
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last_progress).count() > 2.0) {
        last_progress = now;
        const double el = std::chrono::duration<double>(now - t0).count();
        const double rate = sim.steps() / el;
        std::fprintf(stderr, "%s[run] t = %.4f / %.4f s, %.0f steps/s, ETA %.0f s%s",
                     tty ? "\r" : "", sim.time(), duration, rate,
                     (total_steps - sim.steps()) / rate, tty ? "   " : "\n");
      }
    }
  }
  Kokkos::fence();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (options.progress && tty) std::fprintf(stderr, "\n");

  RunSummary s;
  s.steps = sim.steps();
  s.particles = sim.n();
  s.dt = sim.dt();
  s.wall_seconds = wall;
  s.ns_per_particle_step = wall * 1e9 / (static_cast<double>(s.steps) * s.particles);
  std::ostringstream js;
  js << "{\n"
     << "  \"scene\": \"" << scene.name << "\",\n"
     << "  \"steps\": " << s.steps << ",\n"
     << "  \"particles\": " << s.particles << ",\n"
     << "  \"dt\": " << fmt("%.17g", s.dt) << ",\n"
     << "  \"rayleigh_time\": " << fmt("%.17g", sim.rayleigh_dt()) << ",\n"
     << "  \"simulated_time\": " << fmt("%.17g", sim.time()) << ",\n"
     << "  \"backend\": \"" << options.backend << "\",\n"
     << "  \"threads\": " << options.threads << ",\n"
     << "  \"kernel\": \"" << sim.kernel_name() << "\",\n"
     << "  \"neighbor_builds\": " << sim.neighbors().builds << ",\n"
     << "  \"wall_seconds\": " << fmt("%.6f", s.wall_seconds) << ",\n"
     << "  \"ns_per_particle_step\": " << fmt("%.3f", s.ns_per_particle_step) << "\n"
     << "}\n";
  write_file_atomic(options.out_dir + "/summary.json", js.str());
  std::fprintf(stderr, "rolldem: %ld steps in %.2f s (%.1f ns per particle-step), wrote %s\n",
               s.steps, wall, s.ns_per_particle_step, options.out_dir.c_str());
  return s;
}

template RunSummary run_scene<Kokkos::Serial>(const scene::Scene&, const RunOptions&);
#ifdef KOKKOS_ENABLE_OPENMP
template RunSummary run_scene<Kokkos::OpenMP>(const scene::Scene&, const RunOptions&);
#endif

}  // namespace rolldem
