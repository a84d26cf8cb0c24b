// The rows of `rolldem bench error-vs-time`: one run of one case at one setting, its stepping
// wall time and its error against the case's reference; and what is written from them:
// error_vs_time.csv, the markdown table for docs/results.md, the gnuplot script of
// bench_error_vs_time.png.
#pragma once
#include <cmath>
#include <string>
#include <vector>

namespace rolldem::validation {

struct SweepRow {
  std::string case_name;
  double dt_fraction = 0;
  std::string precision = "double";
  double skin = 0;
  double stiffness_scale = 1;
  double run_seconds = 0;
  double error = 0;                 //!< the case's error measure (not finite: the run failed)
  double peak_error = std::nan(""); //!< retaining wall only: |peak P - reference| / reference
  double noise_floor = 0;           //!< the case's spread between equally good runs (0: exact)
  double time_tolerance = 0.05;     //!< run times this close (relative) count as equal
  int packs = 1; //!< retaining wall: the ensemble each setting ran (error of its mean curve)
  bool is_default = false;
  bool on_front = false;
  bool within_noise() const { return noise_floor > 0 && error <= noise_floor; }
};

//! Sets on_front for every row, per case (pareto_front.hpp, with the case's noise floor and
//! time tolerance: the largest of its rows').
void mark_fronts(std::vector<SweepRow>& rows);

//! case,dt_fraction,precision,skin,stiffness_scale,run_seconds,error,peak_error,noise_floor,
//! within_noise,time_tolerance,is_default,on_front,packs (a failed run's error as "inf").
std::string sweep_csv(const std::vector<SweepRow>& rows);

//! One markdown table: every row, the default in bold, the front marked.
std::string sweep_markdown(const std::vector<SweepRow>& rows);

//! A gnuplot script (its data inline) that draws one panel per case to `png`: error against run
//! time on log axes, the front as a line, the default point highlighted and labelled, the noise
//! floor as a dashed line where there is one.
std::string sweep_gnuplot(const std::vector<SweepRow>& rows, const std::string& png);

//! The distinct case names in order of first appearance.
std::vector<std::string> case_names(const std::vector<SweepRow>& rows);

} // namespace rolldem::validation
