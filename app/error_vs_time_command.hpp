// `rolldem bench error-vs-time [--quick] [--out DIR] [--threads N] [--wall-scene FILE]`: every
// case at every setting of the sweep (docs/validation.md), timed and scored against the case's
// reference; writes DIR/error_vs_time.csv, DIR/error_vs_time.md, DIR/bench_error_vs_time.png
// and, for the retaining wall, DIR/noise_floor.csv.
#pragma once
#include <string>

namespace rolldem {

struct ErrorVsTimeCommand {
  std::string out = "out/bench_error_vs_time";
  bool quick = false;
  int threads = 0;        //!< the retaining wall's OpenMP threads (0: all cores)
  std::string wall_scene; //!< default: examples/validation/retaining_wall_mid.toml
  bool wall = true;       //!< --no-wall: the small cases only
};

//! Exit status: 0 written, 1 a run could not be done.
int run_error_vs_time_command(const ErrorVsTimeCommand& command);

} // namespace rolldem
