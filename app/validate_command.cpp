#include "validate_command.hpp"

#include "atomic_file.hpp"
#include "validate/validation_suite.hpp"

#include <Kokkos_Core.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>

namespace rolldem {

int run_validate_command(const ValidateCommand& command) {
  using namespace validation;
  ValidationOptions options;
  options.progress = stdout;
  if (command.dt_fraction > 0)
    options.numerics.dt_fraction = command.dt_fraction;
  std::printf("[validate] backend %s, %d thread(s), dt = %.2f Rayleigh times, skin %.2f r_min\n",
              command.backend.c_str(), command.threads, options.numerics.dt_fraction,
              options.numerics.skin_fraction);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Record> records;
#ifdef KOKKOS_ENABLE_CUDA
  if (command.backend == "cuda")
    records = run_validation<Kokkos::Cuda>(options);
  else
#endif
#ifdef KOKKOS_ENABLE_OPENMP
      if (command.backend == "openmp")
    records = run_validation<Kokkos::OpenMP>(options);
  else
#endif
    records = run_validation<Kokkos::Serial>(options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("\n");
  print_table(stdout, records);
  std::filesystem::create_directories(command.out);
  const std::string path = (std::filesystem::path(command.out) / "validate.json").string();
  write_file_atomic(path, to_json(records));
  std::printf("[validate] %.1f s; wrote %s\n", seconds, path.c_str());
  return all_pass(records) ? 0 : 1;
}

} // namespace rolldem
