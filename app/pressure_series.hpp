//! A push's P(t) as the moved wall's displacement and eq. (6) pressure, read from series.csv, and
//! what is computed from several of them: the error against a reference (the error-vs-time
//! benchmark) and an ensemble's mean curve and peak statistics (`rolldem run --ensemble`).
#pragma once
#include <string>
#include <vector>

namespace rolldem {

struct PressureSeries {
  std::vector<double> disp, pressure; //!< the moved wall's displacement [m] and P [N/m]
  double seconds = 0;                 //!< the run's wall time, when the caller records it
  bool failed = false;                //!< the run stopped (watchdog, error): no curve
  double peak() const;                //!< max P (NaN if empty)
  double peak_displacement() const;   //!< the displacement at the first max P (NaN if empty)
};

//! The `wall`.disp and `wall`.P columns of a series.csv (throws std::runtime_error if absent).
PressureSeries read_pressure_series(const std::string& path, const std::string& wall);

//! P at displacement d, linearly interpolated (clamped at the ends); `s` sorted by disp.
double pressure_at(const PressureSeries& s, double d);

//! RMS over the run of P - P_ref at the same displacement, over the RMS of P_ref (HUGE_VAL for
//! a failed or empty run).
double pressure_error(const PressureSeries& run, const PressureSeries& ref);

//! Mean and sample standard deviation of P over the members, at member 0's displacements up
//! to the smallest final displacement of any member.
struct EnsembleCurve {
  std::vector<double> disp, mean, sd;
};
EnsembleCurve ensemble_curve(const std::vector<PressureSeries>& members);

//! The mean curve as a series (to score it with pressure_error).
PressureSeries mean_series(const EnsembleCurve& c);

//! The noise floor of a mean curve: the RMS difference expected between the mean curves of two
//! independent `members`-pack ensembles of equally good runs, over the mean's RMS,
//! sqrt(2 / members) RMS(sd) / RMS(mean), from one such ensemble's curve. A chaotic push's mean
//! curve is what a setting changes; its single runs differ by the chaos (sd) whatever the setting.
double mean_curve_floor(const EnsembleCurve& c, int members);

//! The members' peaks: mean and sample sd (0 for one member), and the mean displacement at
//! the peak.
struct EnsembleStats {
  int packs = 0;
  double peak_mean = 0, peak_sd = 0, peak_displacement_mean = 0;
};
EnsembleStats ensemble_stats(const std::vector<PressureSeries>& members);

//! disp,P_mean,P_sd,members (one row per displacement of the curve).
std::string ensemble_curve_csv(const EnsembleCurve& c, int members);

} // namespace rolldem
