// Host tests of what `rolldem validate` and `rolldem bench error-vs-time` compute from their runs:
// the run-time-against-error front (hand-made points), the records and their JSON, the sweep's
// CSV, markdown and plot script. The cases' physics is tested through Simulation elsewhere
// (test_rolling_sphere, test_collision, test_stability) and end to end by validate_run.
#include "app/accuracy_report.hpp"
#include "app/ensemble_output.hpp"
#include "app/pressure_series.hpp"
#include "validate/pareto_front.hpp"
#include "validate/sweep_table.hpp"
#include "validate/validation_record.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace rolldem::validation;

std::vector<bool> front(const std::vector<FrontPoint>& p, double floor = 0, double tol = 0) {
  return pareto_front(p, floor, tol);
}

TEST(ParetoFront, KeepsExactlyTheUndominatedPoints) {
  // (seconds, error): a is fastest, c most accurate, b between them on the front, d dominated
  // by b (slower and less accurate), e dominated by c (same error, slower).
  const std::vector<FrontPoint> p = {{1, 1e-1}, {2, 1e-2}, {4, 1e-4}, {3, 2e-2}, {5, 1e-4}};
  EXPECT_EQ(front(p), (std::vector<bool>{true, true, true, false, false}));
}

TEST(ParetoFront, IdenticalPointsAreBothOnIt) {
  const std::vector<FrontPoint> p = {{1, 1e-3}, {1, 1e-3}, {2, 1e-2}};
  EXPECT_EQ(front(p), (std::vector<bool>{true, true, false}));
}

TEST(ParetoFront, FailedRunsAreNeverOnItAndDominateNothing) {
  const std::vector<FrontPoint> p = {{1, HUGE_VAL}, {0.5, std::nan("")}, {3, 1e-2}};
  EXPECT_EQ(front(p), (std::vector<bool>{false, false, true}));
}

TEST(ParetoFront, TimesWithinTheToleranceCountAsEqual) {
  // Same error, 3 % apart in time: with a 5 % tolerance neither dominates, without it the
  // faster one does; 10 % apart the faster one dominates either way.
  const std::vector<FrontPoint> close = {{1.00, 1e-3}, {1.03, 1e-3}};
  EXPECT_EQ(front(close, 0, 0.05), (std::vector<bool>{true, true}));
  EXPECT_EQ(front(close, 0, 0), (std::vector<bool>{true, false}));
  const std::vector<FrontPoint> apart = {{1.0, 1e-3}, {1.1, 1e-3}};
  EXPECT_EQ(front(apart, 0, 0.05), (std::vector<bool>{true, false}));
  // As fast within the tolerance and more accurate: the slightly faster point is dominated.
  const std::vector<FrontPoint> better = {{1.00, 1e-3}, {1.03, 1e-4}};
  EXPECT_EQ(front(better, 0, 0.05), (std::vector<bool>{false, true}));
  EXPECT_EQ(front(better, 0, 0), (std::vector<bool>{true, true}));
  EXPECT_EQ(kTimeTolerance, 0.05);
}

TEST(ParetoFront, ErrorsWithinOnePerCentCountAsEqual) {
  // Equal times, errors 0.01 % apart (float rounding): neither dominates; 5 % apart: the more
  // accurate one does.
  const std::vector<FrontPoint> rounding = {{1.0, 6.878e-3}, {1.0, 6.877e-3}};
  EXPECT_EQ(front(rounding, 0, 0.05), (std::vector<bool>{true, true}));
  const std::vector<FrontPoint> apart = {{1.0, 1.05e-3}, {1.0, 1.0e-3}};
  EXPECT_EQ(front(apart, 0, 0.05), (std::vector<bool>{false, true}));
  // A faster point with an error within 1 % above dominates the slower one.
  const std::vector<FrontPoint> faster = {{1.0, 1.005e-3}, {2.0, 1.0e-3}};
  EXPECT_EQ(front(faster, 0, 0.05), (std::vector<bool>{true, false}));
  EXPECT_EQ(kErrorTolerance, 0.01);
}

TEST(ParetoFront, ErrorsBelowTheNoiseFloorCannotBeToldApart) {
  // Without a floor the slow accurate points are on the front; with a floor of 1e-2 they are
  // all "as good as the floor", so only the fastest of them stays, and the point above the
  // floor stays if it is faster still.
  const std::vector<FrontPoint> p = {{10, 1e-5}, {5, 1e-4}, {2, 5e-3}, {1, 5e-2}};
  EXPECT_EQ(front(p), (std::vector<bool>{true, true, true, true}));
  EXPECT_EQ(front(p, 1e-2), (std::vector<bool>{false, false, true, true}));
}

TEST(ValidationRecord, RelativeErrorAndPass) {
  const Record r = make_record("c", "q", 1.01, 1.0, 0.02);
  EXPECT_NEAR(r.rel_error, 0.01, 1e-15);
  EXPECT_EQ(r.scale, 1.0);
  EXPECT_TRUE(r.pass);
  EXPECT_FALSE(make_record("c", "q", 1.03, 1.0, 0.02).pass);
  EXPECT_NEAR(make_record("c", "q", -0.5, -1.0, 0.6).rel_error, 0.5, 1e-15); // |reference|
  EXPECT_TRUE(make_record("c", "q", 1.02, 1.0, 0.02 + 1e-15).pass);          // <= tolerance
}

TEST(ValidationRecord, ZeroReferenceNeedsAScaleAndNonFiniteValuesFail) {
  EXPECT_THROW(make_record("c", "q", 1e-9, 0, 1e-6), std::invalid_argument);
  const Record r = make_record("c", "drift / radius", 2e-9, 0, 1e-9, 1);
  EXPECT_NEAR(r.rel_error, 2e-9, 1e-24);
  EXPECT_FALSE(r.pass);
  const Record never = make_record("c", "stop time", std::nan(""), 1.0, 1.0);
  EXPECT_FALSE(never.pass);
  EXPECT_TRUE(std::isinf(never.rel_error));
  EXPECT_FALSE(all_pass({}));
  EXPECT_FALSE(all_pass({make_record("a", "q", 1, 1, 0), never}));
  EXPECT_TRUE(all_pass({make_record("a", "q", 1, 1, 0)}));
}

TEST(ValidationRecord, WorstRelativeErrorNeverHidesAFailedMeasurement) {
  EXPECT_NEAR(worst_relative_error({{1.01, 1.0}, {0.97, 1.0}}), 0.03, 1e-15);
  EXPECT_EQ(worst_relative_error({}), 0.0);
  // A sphere that never stopped (NaN distance), in any position: the worst, never skipped.
  EXPECT_TRUE(std::isinf(worst_relative_error({{std::nan(""), 1.0}, {1.01, 1.0}})));
  EXPECT_TRUE(std::isinf(worst_relative_error({{1.01, 1.0}, {std::nan(""), 1.0}})));
  EXPECT_TRUE(std::isinf(worst_relative_error({{HUGE_VAL, 1.0}})));
  EXPECT_TRUE(std::isinf(worst_relative_error({{1.0, 0.0}}))); // no reference to compare with
}

TEST(ValidationRecord, JsonHasTheDocumentedShape) {
  const std::string j = to_json({make_record("rolling \"x\"", "s [m]", 0.5, 0.25, 2),
                                 make_record("b", "t", std::nan(""), 1, 1)});
  EXPECT_EQ(j, "{\"records\": [\n"
               "  {\"case\": \"rolling \\\"x\\\"\", \"quantity\": \"s [m]\", \"value\": 0.5, "
               "\"reference\": 0.25, \"scale\": 0.25, \"rel_error\": 1, \"tolerance\": 2, "
               "\"pass\": true},\n"
               "  {\"case\": \"b\", \"quantity\": \"t\", \"value\": null, \"reference\": 1, "
               "\"scale\": 1, \"rel_error\": null, \"tolerance\": 1, \"pass\": false}\n"
               "]}\n");
}

SweepRow make_row(const std::string& c, double dt, double seconds, double error,
                  bool is_default = false, double floor = 0) {
  SweepRow r;
  r.case_name = c;
  r.dt_fraction = dt;
  r.skin = 0.25;
  r.run_seconds = seconds;
  r.error = error;
  r.is_default = is_default;
  r.noise_floor = floor;
  return r;
}

TEST(SweepTable, FrontsArePerCase) {
  // The same numbers in two cases: each case's front is its own (a's fast point would
  // dominate b's slow one were they one case).
  std::vector<SweepRow> rows = {make_row("a", 0.5, 1, 1e-3), make_row("a", 0.1, 5, 1e-5),
                                make_row("b", 0.2, 10, 1e-3), make_row("b", 0.35, 20, 1e-2)};
  mark_fronts(rows);
  EXPECT_TRUE(rows[0].on_front);
  EXPECT_TRUE(rows[1].on_front);
  EXPECT_TRUE(rows[2].on_front);
  EXPECT_FALSE(rows[3].on_front);
  EXPECT_EQ(case_names(rows), (std::vector<std::string>{"a", "b"}));
}

TEST(SweepTable, NoiseFloorOfACaseDecidesItsFront) {
  std::vector<SweepRow> rows = {make_row("wall", 0.05, 100, 0, false, 1e-2),
                                make_row("wall", 0.2, 20, 3e-3, true, 1e-2),
                                make_row("wall", 0.5, 10, 5e-2, false, 1e-2)};
  mark_fronts(rows);
  EXPECT_FALSE(rows[0].on_front); // the reference itself: as good as the default, 5x slower
  EXPECT_TRUE(rows[1].on_front);
  EXPECT_TRUE(rows[2].on_front);
  EXPECT_TRUE(rows[0].within_noise());
  EXPECT_TRUE(rows[1].within_noise());
  EXPECT_FALSE(rows[2].within_noise());
}

TEST(SweepTable, TimeToleranceOfACaseDecidesItsFront) {
  // 10 % faster at the same error: dominates with the default 5 %, not with a measured 15 %.
  std::vector<SweepRow> rows = {make_row("wall", 0.2, 10, 1e-2, true),
                                make_row("wall", 0.2, 9, 1e-2)};
  mark_fronts(rows);
  EXPECT_FALSE(rows[0].on_front);
  rows[1].time_tolerance = 0.15;
  mark_fronts(rows);
  EXPECT_TRUE(rows[0].on_front);
  EXPECT_TRUE(rows[1].on_front);
}

TEST(SweepTable, CsvColumnsAndValues) {
  std::vector<SweepRow> rows = {make_row("hertz collision", 0.2, 0.5, 6.5e-3, true),
                                make_row("hertz collision", 5.0, 0.1, HUGE_VAL)};
  rows[0].stiffness_scale = 0.1;
  rows[0].packs = 6;
  mark_fronts(rows);
  std::istringstream in(sweep_csv(rows));
  std::string head, a, b, extra;
  std::getline(in, head);
  std::getline(in, a);
  std::getline(in, b);
  EXPECT_FALSE(std::getline(in, extra));
  EXPECT_EQ(head, "case,dt_fraction,precision,skin,stiffness_scale,run_seconds,error,peak_error,"
                  "noise_floor,within_noise,time_tolerance,is_default,on_front,packs");
  EXPECT_EQ(a, "\"hertz collision\",0.2,double,0.25,0.1,0.5,0.0065,,0,0,0.05,1,1,6");
  EXPECT_EQ(b, "\"hertz collision\",5,double,0.25,1,0.1,inf,,0,0,0.05,0,0,1");
}

TEST(SweepTable, MarkdownAndPlotNameEveryCase) {
  std::vector<SweepRow> rows = {make_row("a", 0.2, 1, 1e-3, true),
                                make_row("b", 0.2, 2, 0, true, 1e-2)};
  mark_fronts(rows);
  const std::string md = sweep_markdown(rows);
  EXPECT_NE(md.find("| **a (default)** | 0.20 |"), std::string::npos) << md;
  EXPECT_NE(md.find("(within noise 1.0e-02)"), std::string::npos) << md;
  const std::string gp = sweep_gnuplot(rows, "out.png");
  EXPECT_NE(gp.find("set output \"out.png\""), std::string::npos);
  EXPECT_NE(gp.find("set multiplot layout 1,2"), std::string::npos);
  EXPECT_NE(gp.find("set title \"a\""), std::string::npos);
  EXPECT_NE(gp.find("set title \"b\""), std::string::npos);
  EXPECT_NE(gp.find("noise floor 1.0e-02"), std::string::npos);
  // The zero error of the reference run is drawn at the floor, not dropped off the log axis.
  EXPECT_NE(gp.find("$all1 << EOD\n2 0.01\nEOD"), std::string::npos) << gp;
}

TEST(AccuracyReport, NamesTheChoiceAndItsErrorsOrWhatOverridesIt) {
  rolldem::scene::Simulation s; // the default preset, nothing overridden
  const std::string line = rolldem::accuracy_line(s);
  EXPECT_NE(line.find("accuracy \"balanced\": dt 0.20 Rayleigh times, skin 0.25 r_min, double"),
            std::string::npos)
      << line;
  EXPECT_NE(line.find("hertz collision"), std::string::npos) << line;
  EXPECT_NE(line.find("retaining wall"), std::string::npos) << line;
  s.dt_fraction_given = true;
  s.dt_rayleigh_fraction = 0.5;
  const std::string own = rolldem::accuracy_line(s);
  EXPECT_NE(own.find("dt_fraction = 0.5 overrides the preset"), std::string::npos) << own;
  EXPECT_EQ(own.find("hertz collision"), std::string::npos) << own;
  s.dt = 1e-6;
  s.skin_fraction_given = true;
  s.skin_fraction = 0.4;
  EXPECT_NE(rolldem::accuracy_line(s).find("dt = 1e-06 s, skin_fraction = 0.4 overrides"),
            std::string::npos);
  rolldem::scene::Simulation f; // a precision key other than the preset's overrides it too
  f.precision = rolldem::Precision::Float;
  f.precision_given = true;
  EXPECT_NE(rolldem::accuracy_line(f).find("precision = \"float\" overrides the preset"),
            std::string::npos)
      << rolldem::accuracy_line(f);
}

// --- ensembles (app/pressure_series.hpp, app/ensemble_output.hpp) ---------------------------

rolldem::PressureSeries series(std::vector<double> disp, std::vector<double> p) {
  rolldem::PressureSeries s;
  s.disp = std::move(disp);
  s.pressure = std::move(p);
  return s;
}

TEST(Ensemble, PeakStatisticsOfHandMadeSeries) {
  // Peaks 1, 2, 3 at displacements 1, 2, 2 mm: mean 2, sample sd 1, mean peak place 5/3 mm.
  const std::vector<rolldem::PressureSeries> m = {series({0, 1e-3, 2e-3}, {0, 1, 0.5}),
                                                  series({0, 1e-3, 2e-3}, {0, 1, 2}),
                                                  series({0, 1e-3, 2e-3, 3e-3}, {0, 2, 3, 1})};
  const rolldem::EnsembleStats s = rolldem::ensemble_stats(m);
  EXPECT_EQ(s.packs, 3);
  EXPECT_DOUBLE_EQ(s.peak_mean, 2);
  EXPECT_DOUBLE_EQ(s.peak_sd, 1);
  EXPECT_NEAR(s.peak_displacement_mean, 5e-3 / 3, 1e-15);
  // A failed member does not count.
  std::vector<rolldem::PressureSeries> with_failed = m;
  with_failed.push_back(series({0, 1e-3}, {0, 100}));
  with_failed.back().failed = true;
  EXPECT_EQ(rolldem::ensemble_stats(with_failed).packs, 3);
  EXPECT_DOUBLE_EQ(rolldem::ensemble_stats(with_failed).peak_mean, 2);
}

TEST(Ensemble, MeanCurveOnTheFirstMembersGridUpToTheShortestMember) {
  // Member 1 is sampled elsewhere: interpolated at member 0's displacements; member 2 ends at
  // 1.5 mm, so the curve does too.
  const std::vector<rolldem::PressureSeries> m = {series({0, 1e-3, 2e-3}, {0, 10, 20}),
                                                  series({0, 2e-3}, {0, 40}),
                                                  series({0, 1.5e-3}, {0, 22.5})};
  const rolldem::EnsembleCurve c = rolldem::ensemble_curve(m);
  ASSERT_EQ(c.disp.size(), 2u);
  EXPECT_DOUBLE_EQ(c.disp[1], 1e-3);
  EXPECT_DOUBLE_EQ(c.mean[1], 15); // 10, 20, 15
  EXPECT_DOUBLE_EQ(c.sd[1], 5);
  EXPECT_DOUBLE_EQ(c.sd[0], 0);
  const std::string csv = rolldem::ensemble_curve_csv(c, 3);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "disp,P_mean,P_sd,members");
  EXPECT_NE(csv.find("0.001,15,5,3\n"), std::string::npos) << csv;
}

TEST(Ensemble, RowHasTheColumnsOfTheHeader) {
  rolldem::scene::Scene s;
  rolldem::scene::Material m;
  m.name = "glass";
  m.rolling_angle_deg = 30;
  m.rolling_model = rolldem::scene::RollingModel::Epsd;
  s.materials = {m};
  rolldem::scene::Particle p;
  p.material = "glass";
  s.particles = {p};
  rolldem::scene::Stage push;
  push.move_wall = "gamma";
  push.wall_velocity = {-0.03, 0, 0.04};
  rolldem::EnsembleStats st;
  st.packs = 5;
  st.peak_mean = 700;
  st.peak_sd = 11;
  st.peak_displacement_mean = 2.5e-3;
  const std::string row = rolldem::ensemble_row(s, {push}, "psi30", st, 1e-9, false);
  EXPECT_EQ(row, "psi30,epsd,30,0.05,5,700,11,0.0025,1e-09,jittered");
  // Independent deposits: no jitter.
  EXPECT_EQ(rolldem::ensemble_row(s, {push}, "psi30", st, 1e-9, true),
            "psi30,epsd,30,0.05,5,700,11,0.0025,0,independent");
  const std::string head = rolldem::kEnsembleColumns;
  EXPECT_EQ(std::count(head.begin(), head.end(), ','), std::count(row.begin(), row.end(), ','));
}

TEST(Ensemble, PressureErrorAgainstAReference) {
  const rolldem::PressureSeries ref = series({0, 1e-3, 2e-3}, {0, 10, 20});
  EXPECT_DOUBLE_EQ(rolldem::pressure_error(ref, ref), 0);
  // 10 % high everywhere: RMS error 0.1.
  EXPECT_NEAR(rolldem::pressure_error(series({0, 1e-3, 2e-3}, {0, 11, 22}), ref), 0.1, 1e-12);
  rolldem::PressureSeries failed = ref;
  failed.failed = true;
  EXPECT_EQ(rolldem::pressure_error(failed, ref), HUGE_VAL);
}

TEST(Ensemble, MeanSeriesIsTheMeanCurve) {
  const rolldem::EnsembleCurve c = rolldem::ensemble_curve(
      {series({0, 1e-3, 2e-3}, {0, 10, 20}), series({0, 1e-3, 2e-3}, {0, 20, 30})});
  const rolldem::PressureSeries m = rolldem::mean_series(c);
  EXPECT_EQ(m.disp, c.disp);
  EXPECT_EQ(m.pressure, (std::vector<double>{0, 15, 25}));
  EXPECT_FALSE(m.failed);
}

TEST(Ensemble, MeanCurveFloorOfHandMadeMembers) {
  // Offsets -1, 0, +1 on a mean of 10: sd 1 everywhere, so sqrt(2/3) * 1 / 10.
  const rolldem::EnsembleCurve c =
      rolldem::ensemble_curve({series({1e-3, 2e-3}, {9, 9}), series({1e-3, 2e-3}, {10, 10}),
                               series({1e-3, 2e-3}, {11, 11})});
  EXPECT_NEAR(rolldem::mean_curve_floor(c, 3), std::sqrt(2.0 / 3) / 10, 1e-15);
  // One pack has no spread to judge by.
  EXPECT_EQ(rolldem::mean_curve_floor(rolldem::ensemble_curve({series({1e-3}, {9})}), 1), HUGE_VAL);
}

// What the floor means: two independent N-member ensembles of equally good runs (a curve plus
// independent noise) have mean curves whose pressure_error is, in RMS over many draws, the floor
// computed from one of them. A floor off by sqrt(N) or sqrt(2) fails this.
TEST(Ensemble, MeanCurveFloorIsTheSpreadOfTwoEnsemblesMeans) {
  unsigned long long state = 12345;
  auto uniform = [&] { // a 64-bit LCG: the same draws with every standard library
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return ((state >> 11) + 0.5) / 9007199254740992.0;
  };
  auto normal = [&] {
    return std::sqrt(-2 * std::log(uniform())) * std::cos(6.283185307179586 * uniform());
  };
  const int n = 6, points = 200, trials = 400;
  std::vector<double> disp(points);
  for (int k = 0; k < points; ++k)
    disp[k] = 1e-5 * (k + 1);
  auto draw = [&] {
    std::vector<rolldem::PressureSeries> m;
    for (int j = 0; j < n; ++j) {
      std::vector<double> p(points);
      for (int k = 0; k < points; ++k)
        p[k] = 100 + 50 * std::sin(k * 0.03) + 8 * normal();
      m.push_back(series(disp, p));
    }
    return rolldem::ensemble_curve(m);
  };
  double e2 = 0, floor = 0;
  for (int t = 0; t < trials; ++t) {
    const rolldem::EnsembleCurve a = draw(), b = draw();
    const double e = rolldem::pressure_error(rolldem::mean_series(a), rolldem::mean_series(b));
    e2 += e * e / trials;
    floor += rolldem::mean_curve_floor(b, n) / trials;
  }
  EXPECT_NEAR(std::sqrt(e2), floor, 0.05 * floor) << "floor " << floor;
}

} // namespace
