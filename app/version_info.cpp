#include "version_info.hpp"

#include "rolldem_git_commit.h" // generated at build time (cmake/git_commit.cmake)
#include "scene/accuracy_presets.hpp"
#ifdef ROLLDEM_WITH_MPI
#include "parallel/mpi_context.hpp"
#endif

#include <Kokkos_Core.hpp>

#include <string>

#ifndef ROLLDEM_VERSION
#define ROLLDEM_VERSION "unknown"
#endif

namespace rolldem {

std::string version_text() {
  std::string backends;
  auto add = [&](const char* b) { backends += backends.empty() ? b : std::string(", ") + b; };
#ifdef KOKKOS_ENABLE_SERIAL
  add("serial");
#endif
#ifdef KOKKOS_ENABLE_OPENMP
  add("openmp");
#endif
#ifdef KOKKOS_ENABLE_CUDA
  add("cuda"); // instantiated whenever Kokkos has it (kernels/CMakeLists.txt); HIP is not
#endif
  // KOKKOS_VERSION is major * 10000 + minor * 100 + patch in 3.x and 4.x.
  const int kv = KOKKOS_VERSION;
  const std::string kokkos = std::to_string(kv / 10000) + "." + std::to_string(kv / 100 % 100) +
                             "." + std::to_string(kv % 100);
#ifdef ROLLDEM_WITH_MPI
  const std::string mpi = "MPI: " + parallel::mpi_library_version() + " (ROLLDEM_MPI=ON)\n";
#else
  const std::string mpi = "MPI: not built in (ROLLDEM_MPI=OFF)\n";
#endif
  const scene::AccuracyPreset& preset = *scene::accuracy_preset(scene::kDefaultAccuracy);
  return std::string("rolldem ") + ROLLDEM_VERSION + " (commit " + ROLLDEM_GIT_COMMIT + ")\n" +
         "Kokkos " + kokkos + "; backends: " + backends + "\n" + mpi +
         "default precision: " + preset.precision + " (accuracy \"" + preset.name + "\")\n";
}

} // namespace rolldem
