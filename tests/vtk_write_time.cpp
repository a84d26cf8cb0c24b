// Time per VTK frame of a synthetic state: an n x n x n lattice of touching spheres (27,000 for
// n = 30, the size of the retaining-wall pack) in a box of five walls, written `files` times by
// the run's own VtkOutput into a temporary folder (docs/results.md has the measurement):
//
//   vtk_write_time [n = 30] [files = 5] [backend threads: as Kokkos' --kokkos-num-threads]
//
// Prints ms per frame in all (the contact and layer kernels, the host mirrors, both .vtp files
// and both .pvd files, each written to a temporary, fsync'ed and renamed), the time of building
// and encoding the particles' file in memory alone (timed apart, so without file I/O), and the
// files' sizes. ctest runs it on
// 1,000 spheres as a smoke test. OpenMP threads wait passively unless OMP_WAIT_POLICY is set, as
// in `rolldem run` (spinning waits on a busy machine made one 1,000-sphere frame take 25 ms
// instead of 1.3 ms).
#include "app/vtk_output.hpp"
#include "app/wait_policy.hpp"
#include "kernels/simulation.hpp"
#include "setup/simulation_config.hpp"
#include "validate/scene_builders.hpp"

#include <Kokkos_Core.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <unistd.h>

namespace {

using namespace rolldem;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

int run(int n, int files) {
  const double r = 0.001, a = 1.999 * r; // spacing: every neighbour touches
  scene::Scene s =
      validation::empty_scene({validation::glass_material("glass", 0.75, 30, 10)}, {0, 0, -9.81});
  s.output.vtk_every = 1;
  const double side = (n - 1) * a + 2 * r;
  s.walls = {validation::plane_wall("floor", {0, 0, 0}, {0, 0, 1}, "glass"),
             validation::plane_wall("left", {0, 0, 0}, {1, 0, 0}, "glass"),
             validation::plane_wall("right", {side, 0, 0}, {-1, 0, 0}, "glass"),
             validation::plane_wall("front", {0, 0, 0}, {0, 1, 0}, "glass"),
             validation::plane_wall("back", {0, side, 0}, {0, -1, 0}, "glass")};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        s.particles.push_back(
            validation::ball(r, {r + i * a, r + j * a, r + k * a}, {0, 0, 0}, "glass"));
  using Sim = Simulation<Kokkos::DefaultExecutionSpace>;
  Sim sim(simulation_config(s));
  sim.step();

  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("rolldem_vtk_write_time_" + std::to_string(::getpid())))
                              .string();
  double total = 0, build = 0;
  std::size_t bytes = 0;
  {
    VtkOutput<Sim> out(sim, s, dir);
    VtkFrame<Sim> frame(8);
    for (int f = 0; f < files; ++f) {
      auto t0 = Clock::now();
      out.write(sim);
      total += ms_since(t0);
      t0 = Clock::now();
      std::ostringstream memory;
      vtk::write_polydata(memory, frame.particles(sim));
      build += ms_since(t0);
      bytes = memory.str().size();
    }
  }
  const auto walls = std::filesystem::file_size(dir + "/vtk/walls_00000.vtp");
  std::filesystem::remove_all(dir);
  std::printf(
      "vtk_write_time: %d spheres on %s: %.1f ms per frame over %d frames; the "
      "particles' file built and encoded in memory, timed apart: %.1f ms; particles file %.2f MB "
      "(%.0f bytes per sphere), walls file %.1f kB\n",
      sim.n(), Kokkos::DefaultExecutionSpace::name(), total / files, files, build / files,
      bytes / 1e6, static_cast<double>(bytes) / sim.n(), walls / 1e3);
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  rolldem::default_to_passive_waits(argv); // as `rolldem run` does (app/wait_policy.hpp)
  Kokkos::initialize(argc, argv);
  int rc = 0;
  {
    const int n = argc > 1 ? std::atoi(argv[1]) : 30;
    const int files = argc > 2 ? std::atoi(argv[2]) : 5;
    rc = n > 0 && files > 0 ? run(n, files) : 2;
  }
  Kokkos::finalize();
  return rc;
}
