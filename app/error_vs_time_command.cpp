// The error-vs-time sweep. The small cases (validate/cases.hpp) run on Serial, one thread: a
// few spheres, where threads only add synchronisation. The retaining wall runs on OpenMP (when
// built in) at the chosen thread count, every setting alike, through run_scene as a user's run
// would: its packs and pushes are ordinary output folders under DIR/wall/, their logs go to
// DIR/wall/runs.log.
#include "error_vs_time_command.hpp"

#include "atomic_file.hpp"
#include "kernels/restitution.hpp"
#include "pressure_series.hpp"
#include "run_driver.hpp"
#include "scene/accuracy_presets.hpp"
#include "scene/pack_io.hpp"
#include "scene/pack_jitter.hpp"
#include "validate/cases.hpp"
#include "validate/pareto_front.hpp"
#include "validate/sweep_table.hpp"
#include "validate/validation_record.hpp"

#include <Kokkos_Core.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#ifndef ROLLDEM_SOURCE_DIR
#define ROLLDEM_SOURCE_DIR "."
#endif

namespace rolldem {

namespace {

using namespace validation;
namespace fs = std::filesystem;
using scene::RollingModel;

const double kDefaultDt = scene::Simulation{}.dt_rayleigh_fraction;
const double kDefaultSkin = scene::Simulation{}.skin_fraction;
const std::vector<double> kDts = {0.05, 0.1, 0.2, 0.35, 0.5};
const std::vector<double> kSkins = {0.1, 0.25, 0.5};
const Precision kDefaultPrecision = scene::Simulation{}.precision;
// The precisions this build has (ROLLDEM_PRECISIONS), the default's first.
std::vector<Precision> other_precisions() {
  std::vector<Precision> out;
  for (Precision p : {Precision::Double, Precision::Mixed, Precision::Float})
    if (p != kDefaultPrecision && precision_built(p))
      out.push_back(p);
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Relative standard deviation of a sample (0 for fewer than two).
double relative_sd(const std::vector<double>& v) {
  if (v.size() < 2)
    return 0;
  double mean = 0, var = 0;
  for (double x : v)
    mean += x / v.size();
  for (double x : v)
    var += (x - mean) * (x - mean) / (v.size() - 1);
  return mean > 0 ? std::sqrt(var) / mean : 0;
}

// Timing noise of one case: the relative sd of each setting's repeats (the same work), over all
// its settings (the median, so one disturbed setting does not widen it). Times within twice it
// (at least kTimeTolerance) count as equal on the case's front.
class TimingNoise {
public:
  void add(const std::vector<double>& repeats) { sds_.push_back(relative_sd(repeats)); }
  double tolerance() const {
    return sds_.empty() ? kTimeTolerance : std::max(kTimeTolerance, 2 * median(sds_));
  }

private:
  std::vector<double> sds_;
};

// One timing of `once` (returning {seconds, error}): it runs until `min_seconds` have passed (at
// least once, at most 50 times) and gives the mean time of one run.
template <class Once>
double timed_once(Once once, double min_seconds) {
  double total = 0;
  int runs = 0;
  while ((runs == 0 || total < min_seconds) && runs < 50) {
    total += once().first;
    ++runs;
  }
  return total / runs;
}

// Sets the case's time tolerance on its rows from `first` on.
void set_tolerance(std::vector<SweepRow>& rows, size_t first, const TimingNoise& noise) {
  for (size_t k = first; k < rows.size(); ++k)
    rows[k].time_tolerance = noise.tolerance();
  std::printf("[bench] %s: run-to-run timing spread -> times within %.1f %% count as equal\n",
              rows[first].case_name.c_str(), 100 * noise.tolerance());
}

SweepRow row(const std::string& name, const Numerics& n, double seconds, double error) {
  SweepRow r;
  r.case_name = name;
  r.dt_fraction = n.dt_fraction;
  r.skin = n.skin_fraction;
  r.precision = precision_name(n.precision);
  r.run_seconds = seconds;
  r.error = std::isfinite(error) ? error : HUGE_VAL;
  r.is_default = n.dt_fraction == kDefaultDt && n.skin_fraction == kDefaultSkin &&
                 n.precision == kDefaultPrecision;
  return r;
}

void print_row(const SweepRow& r) {
  std::printf("[bench] %-30s dt %.2f t_R  skin %.2f  %-6s  stiffness x%-5g %10.4g s  error %.3e",
              r.case_name.c_str(), r.dt_fraction, r.skin, r.precision.c_str(), r.stiffness_scale,
              r.run_seconds, r.error);
  if (std::isfinite(r.peak_error))
    std::printf("  peak error %.3e", r.peak_error);
  std::printf("\n");
  std::fflush(stdout);
}

// --- the small cases --------------------------------------------------------------------------

// One small case over the grid of steps and skins, then the other precisions at the default
// step and skin: `measure(numerics)` -> {seconds, error}. The error is that of a first, untimed
// run (the runs are deterministic). The time is the median of `repeats` rounds, each of which
// times every setting once, in turn: a drift of the machine's speed during the case then
// reaches every setting alike, and it shows in the rounds' spread, which sets the case's time
// tolerance. (Timing each setting's repeats back to back left a drift of ~10 % between rows
// that the tolerance, made from those repeats, did not cover.)
template <class Measure>
void small_case(const std::string& name, int repeats, double min_seconds, Measure measure,
                std::vector<SweepRow>& rows) {
  const size_t first = rows.size();
  TimingNoise noise;
  std::vector<Numerics> grid;
  for (double skin : kSkins)
    for (double dt : kDts)
      grid.push_back(Numerics{dt, skin, kDefaultPrecision});
  for (Precision p : other_precisions())
    grid.push_back(Numerics{kDefaultDt, kDefaultSkin, p});
  std::vector<double> errors;
  for (const Numerics& n : grid)
    errors.push_back(measure(n).second);
  std::vector<std::vector<double>> seconds(grid.size());
  for (int round = 0; round < repeats; ++round)
    for (size_t k = 0; k < grid.size(); ++k)
      seconds[k].push_back(timed_once([&] { return measure(grid[k]); }, min_seconds));
  for (size_t k = 0; k < grid.size(); ++k) {
    noise.add(seconds[k]);
    rows.push_back(row(name, grid[k], median(seconds[k]), errors[k]));
    print_row(rows.back());
  }
  set_tolerance(rows, first, noise);
}

// fn(policy): a case run in the numerics' precision (the policy picks the Simulation type).
template <class Fn>
auto in_precision(const Numerics& n, Fn&& fn) {
  return with_precision(n.precision, [&](auto p) { return fn(p); });
}

// Fig. 1: the largest relative stop-distance error of the three spheres (psi = 5, 15, 25).
void rolling_case(RollingModel model, int repeats, std::vector<SweepRow>& rows) {
  const std::vector<double> psis = {5, 15, 25};
  small_case(
      std::string("rolling sphere ") + (model == RollingModel::Cdt ? "CDT" : "EPSD"), repeats, 0,
      [&](const Numerics& n) {
        const RollingRun run = in_precision(
            n, [&](auto p) { return rolling_stops<Kokkos::Serial, decltype(p)>(model, psis, n); });
        std::vector<std::pair<double, double>> measured;
        for (size_t k = 0; k < psis.size(); ++k)
          measured.emplace_back(run.spheres[k].distance, fig1::exact(psis[k]).s);
        return std::pair{run.run_seconds, worst_relative_error(measured)};
      },
      rows);
}

// Hertz head-on collisions (e = 0.75; v = 0.2 and 3 m/s; r2/r1 = 1 and 2): the larger of the
// duration and restitution errors over the four. Each collision takes well under a millisecond:
// repeated until 0.2 s have passed.
void collision_case(int repeats, std::vector<SweepRow>& rows) {
  const double e = 0.75, r1 = 1e-3;
  small_case(
      "hertz collision", repeats, 0.2,
      [&](const Numerics& n) {
        double seconds = 0;
        std::vector<std::pair<double, double>> measured;
        for (double ratio : {1.0, 2.0})
          for (double v0 : {0.2, 3.0}) {
            const double r2 = ratio * r1;
            const Measured m = in_precision(n, [&](auto p) {
              return pair_collision<Kokkos::Serial, decltype(p)>(e, r1, r2, v0, n);
            });
            const double m1 = mass_of(r1), m2 = mass_of(r2);
            const double t = hertz_duration(damping_for_restitution(e), m1 * m2 / (m1 + m2),
                                            r1 * r2 / (r1 + r2), v0);
            // A contact that never ended has duration -1 - t_start < 0: not finite below.
            measured.emplace_back(m.duration > 0 ? m.duration : std::nan(""), t);
            measured.emplace_back(m.restitution, e);
            seconds += m.run_seconds;
          }
        return std::pair{seconds, worst_relative_error(measured)};
      },
      rows);
}

// --- the retaining wall -----------------------------------------------------------------------

// Sends stderr to a file while alive (run_scene's messages: one block per run).
class StderrTo {
public:
  explicit StderrTo(const std::string& path) {
    std::fflush(stderr);
    saved_ = fcntl(2, F_DUPFD_CLOEXEC, 3);
    if (saved_ < 0)
      return; // cannot restore it later: leave stderr alone
    const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd >= 0) {
      dup2(fd, 2);
      close(fd);
    }
  }
  ~StderrTo() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      dup2(saved_, 2);
      close(saved_);
    }
  }
  StderrTo(const StderrTo&) = delete;
  StderrTo& operator=(const StderrTo&) = delete;

private:
  int saved_ = -1;
};

template <class Space>
class WallCase {
public:
  WallCase(const std::string& scene_path, const std::string& dir, int threads)
      : base_(scene::parse_scene_file(scene_path)), dir_(dir), threads_(threads) {
    if (base_.variants.size() != 1)
      throw scene::SceneError(scene_path + ": the wall case needs exactly one [[variants]]");
    for (const auto& st : base_.stages) {
      if (!st.move_wall.empty())
        wall_ = st.move_wall;
      if (!st.save_pack.empty())
        pack_name_ = st.save_pack;
    }
    if (wall_.empty() || pack_name_.empty())
      throw scene::SceneError(scene_path + ": the wall case needs a save_pack stage and a stage "
                                           "that moves a wall");
    fs::create_directories(dir_);
    log_ = (fs::path(dir_) / "runs.log").string();
  }

  // The pack at stiffness scale s (scaled(s)), made once and reused while the scene is unchanged.
  std::string pack(double s) {
    const std::string d = dir_ + "/pack_E" + tag(s);
    StderrTo quiet(log_);
    run_scene<Space>(scaled(s), options(d, false));
    return d + "/" + pack_name_;
  }

  // One push from `pack_path` at stiffness s with these numerics.
  PressureSeries push(const std::string& pack_path, double s, const Numerics& n,
                      const std::string& name) {
    const std::string d = dir_ + "/" + name;
    fs::remove_all(d);
    fs::create_directories(d);
    fs::copy_file(pack_path, d + "/" + pack_name_);
    scene::Scene sc = scaled(s);
    apply(n, sc);
    PressureSeries p;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      StderrTo quiet(log_);
      RunOptions o = options(d, true);
      const RunSummary summary = run_scene<Space>(sc, o);
      p = read_pressure_series(d + "/" + base_.variants[0].name + "/series.csv", wall_);
      p.seconds = summary.wall_seconds; // the stage loop: steps, watchdog, series rows
    } catch (const WatchdogError&) {
      p.failed = true; // unstable at this setting: no error to give
      std::printf("[bench] %s: the watchdog stopped the run (see %s)\n", name.c_str(),
                  log_.c_str());
    } catch (const std::exception& e) {
      p.failed = true;
      std::printf("[bench] %s: the run failed: %s\n", name.c_str(), e.what());
    }
    if (p.failed)
      p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return p;
  }

  // The pack (of stiffness scale s) with every centre moved by a uniform amount in [-a, a] per
  // coordinate.
  std::string jittered(const std::string& pack_path, double s, double a, unsigned seed) {
    scene::Pack pack = scene::read_pack(pack_path);
    pack.particles =
        scene::jittered(pack.particles, a, seed, base_.simulation.max_overlap_fraction);
    const std::string path = dir_ + "/pack_E" + tag(s) + "_jitter_" + std::to_string(seed) + ".csv";
    scene::write_pack(path, pack);
    return path;
  }

private:
  static std::string tag(double s) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", s);
    return b;
  }
  // Every modulus x s. The packing stages keep their absolute moduli (modulus_scale / s) up to
  // the scaled material's: the same soft deposit, ending at the scaled stiffness (at s = 0.01
  // this is the --quick schedule of examples/retaining_wall.toml). Scaling them too would
  // deposit at 1e-5 E, where impacts overlap spheres by more than the watchdog allows.
  scene::Scene scaled(double s) const {
    scene::Scene sc = base_;
    for (auto& m : sc.materials)
      m.youngs_modulus *= s;
    int last_pack = -1;
    for (size_t k = 0; k < sc.stages.size(); ++k)
      if (!sc.stages[k].save_pack.empty())
        last_pack = static_cast<int>(k);
    for (int k = 0; k <= last_pack; ++k)
      sc.stages[k].modulus_scale = std::min(sc.stages[k].modulus_scale / s, 1.0);
    // The saved pack's fingerprint covers the parsed file; these edits are made here, so they
    // are added to it (a pack of another scale or schedule is never reused).
    sc.packing_recipe += "\n# rolldem bench error-vs-time: stiffness x" + tag(s) +
                         ", packing "
                         "stages at min(modulus_scale / s, 1)\n";
    return sc;
  }
  RunOptions options(const std::string& d, bool push_only) const {
    RunOptions o;
    o.out_dir = d;
    o.backend = std::is_same_v<Space, Kokkos::Serial> ? "serial" : "openmp";
    o.threads = threads_;
    o.progress = false;
    o.shared_only = !push_only;
    if (push_only)
      o.only_variant = base_.variants[0].name;
    return o;
  }

  scene::Scene base_;
  std::string dir_, log_, wall_, pack_name_;
  int threads_;
};

// One setting's ensemble: the push from each member pack, scored by its mean curve.
struct WallEnsemble {
  std::vector<PressureSeries> members;
  std::vector<double> seconds; //!< each member's stage-loop time
  bool failed = false;         //!< a member failed: no mean curve, no error
  EnsembleCurve curve;
  EnsembleStats stats;
  double median_seconds() const { return median(seconds); }
};

// A chaotic push is scored by its ensemble: the same N packs (the saved one and N-1 copies
// jittered by 1e-9 m, seeds 1..N-1) at every setting, the error being that of the mean P curve
// against the reference's mean curve. A single run's error is mostly the chaos (docs/validation.md,
// "The noise floor"); the mean curve is what a setting shifts.
template <class Space>
void wall_case(const ErrorVsTimeCommand& cmd, int threads, std::vector<SweepRow>& rows,
               std::string& noise_csv) {
  const std::string name = "retaining wall";
  WallCase<Space> wall(cmd.wall_scene, cmd.out + "/wall", threads);
  // Reference: dt = 0.05 t_R (quick: 0.1), default skin, true stiffness.
  const double ref_dt = cmd.quick ? 0.1 : 0.05;
  const std::vector<double> stiffness = {1, 0.1, 0.01};
  const std::vector<double> dts = cmd.quick ? std::vector<double>{0.1, 0.2, 0.5}
                                            : std::vector<double>{0.05, 0.1, 0.2, 0.35, 0.5};
  const int packs = cmd.quick ? 3 : 6;
  const double jitter = 1e-9; // m per coordinate: far below any physical scale of the pack

  std::printf("[bench] retaining wall: packs (reused when unchanged), %d per setting ...\n", packs);
  std::fflush(stdout);
  std::map<double, std::vector<std::string>> member_packs;
  for (double s : stiffness) {
    const std::string saved = wall.pack(s);
    member_packs[s] = {saved};
    for (int k = 1; k < packs; ++k)
      member_packs[s].push_back(wall.jittered(saved, s, jitter, static_cast<unsigned>(k)));
  }
  TimingNoise timing;
  auto ensemble = [&](double s, const Numerics& n, const std::string& label) {
    WallEnsemble e;
    for (int k = 0; k < packs && !e.failed; ++k) {
      PressureSeries p = wall.push(member_packs[s][k], s, n, label + "_" + std::to_string(k));
      e.seconds.push_back(p.seconds);
      e.failed = p.failed;
      e.members.push_back(std::move(p));
    }
    if (!e.failed) {
      e.curve = ensemble_curve(e.members);
      e.stats = ensemble_stats(e.members);
      timing.add(e.seconds); // the members do the same work: their spread is the timing noise
    }
    return e;
  };

  const Numerics ref_n{ref_dt, kDefaultSkin};
  const WallEnsemble ref = ensemble(1, ref_n, "reference");
  if (ref.failed || ref.curve.disp.size() < 2)
    throw std::runtime_error("the retaining wall's reference ensemble failed or wrote no P(t)");
  const PressureSeries ref_mean = mean_series(ref.curve);
  const double floor = mean_curve_floor(ref.curve, packs);
  const double peak_floor = std::sqrt(2.0 / packs) * ref.stats.peak_sd / ref.stats.peak_mean;

  std::ostringstream nc;
  nc << "member,seed,jitter_m,peak_P,error_vs_mean\n";
  for (int k = 0; k < packs; ++k)
    nc << k << ',' << k << ',' << (k ? jitter : 0.0) << ',' << ref.members[k].peak() << ','
       << pressure_error(ref.members[k], ref_mean) << '\n';
  nc << "mean_curve_floor,,,," << floor << '\n';
  noise_csv = nc.str();
  std::printf("[bench] retaining wall reference: %d packs, peak P %.2f +- %.2f N/m; noise floor of "
              "a %d-pack mean curve %.3e (peak %.3e)\n",
              packs, ref.stats.peak_mean, ref.stats.peak_sd, packs, floor, peak_floor);
  std::fflush(stdout);

  const size_t first = rows.size();
  auto add = [&](double s, const Numerics& n, const WallEnsemble& e) {
    SweepRow r = row(name, n, e.median_seconds(),
                     e.failed ? HUGE_VAL : pressure_error(mean_series(e.curve), ref_mean));
    r.stiffness_scale = s;
    r.is_default = r.is_default && s == 1;
    r.peak_error = e.failed ? HUGE_VAL : std::fabs(e.stats.peak_mean / ref.stats.peak_mean - 1);
    r.noise_floor = floor;
    r.packs = packs;
    rows.push_back(r);
    print_row(r);
  };
  for (double s : stiffness)
    for (double dt : dts) {
      const Numerics n{dt, kDefaultSkin};
      add(s, n, s == 1 && dt == ref_dt ? ref : ensemble(s, n, "run"));
    }
  for (double skin : kSkins)
    if (skin != kDefaultSkin)
      add(1, Numerics{kDefaultDt, skin}, ensemble(1, Numerics{kDefaultDt, skin}, "run"));
  for (Precision p : other_precisions()) {
    const Numerics n{kDefaultDt, kDefaultSkin, p};
    add(1, n, ensemble(1, n, "run"));
  }
  set_tolerance(rows, first, timing);
}

// Installed (cmake --install): P/share/rolldem/examples/... beside P/bin/rolldem; else the
// source tree the binary was built from.
std::string default_wall_scene() {
  const std::string rel = "examples/validation/retaining_wall_mid.toml";
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share/rolldem" / rel;
    if (fs::exists(installed))
      return installed.string();
  }
  return std::string(ROLLDEM_SOURCE_DIR) + "/" + rel;
}

// Reports the accuracy presets' table (scene/accuracy_presets.hpp) against this sweep: whether
// each preset's settings are on every case's front, and (full sweep only: --quick has another
// wall reference) whether its recorded errors are this sweep's. It reports; it does not fail.
void check_presets(const std::vector<SweepRow>& rows, bool partial) {
  for (const auto& p : scene::kAccuracyPresets)
    for (const auto& m : p.measured) {
      const SweepRow* hit = nullptr;
      for (const auto& r : rows)
        if (r.case_name == m.case_name && r.dt_fraction == p.dt_fraction &&
            r.skin == p.skin_fraction && r.stiffness_scale == 1 && r.precision == p.precision)
          hit = &r;
      if (!hit)
        continue;
      const bool same = std::fabs(hit->error - m.error) <= 1e-3 * std::max(m.error, 1e-12) ||
                        (m.error == 0 && hit->error < 1e-12);
      std::printf("[bench] preset %-9s %-20s error %.3e (table %.3e)%s%s\n", p.name, m.case_name,
                  hit->error, m.error, hit->on_front ? ", on the front" : ", NOT on the front",
                  partial || same ? "" : "; the table is stale: update scene/accuracy_presets.hpp");
    }
}

} // namespace

int run_error_vs_time_command(const ErrorVsTimeCommand& cmd) {
  ErrorVsTimeCommand c = cmd;
  if (c.wall_scene.empty())
    c.wall_scene = default_wall_scene();
  fs::create_directories(c.out);
  const auto t0 = std::chrono::steady_clock::now();
  const int repeats = c.quick ? 3 : 5;
  std::vector<SweepRow> rows;
  rolling_case(RollingModel::Cdt, repeats, rows);
  rolling_case(RollingModel::Epsd, repeats, rows);
  collision_case(repeats, rows);
  std::string noise;
  int threads = 1;
  if (c.wall) {
#ifdef KOKKOS_ENABLE_OPENMP
    threads = Kokkos::OpenMP().concurrency();
    wall_case<Kokkos::OpenMP>(c, threads, rows, noise);
#else
    wall_case<Kokkos::Serial>(c, threads, rows, noise);
#endif
  }
  mark_fronts(rows);
  const std::string csv = c.out + "/error_vs_time.csv", png = c.out + "/bench_error_vs_time.png";
  write_file_atomic(csv, sweep_csv(rows));
  write_file_atomic(c.out + "/error_vs_time.md", sweep_markdown(rows));
  if (!noise.empty())
    write_file_atomic(c.out + "/noise_floor.csv", noise);
  const std::string gp = c.out + "/bench_error_vs_time.gp";
  write_file_atomic(gp, sweep_gnuplot(rows, png));
  std::string quoted = "'";
  for (char ch : gp)
    quoted += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  const std::string plot = "gnuplot " + quoted + "'";
  if (std::system(plot.c_str()) != 0)
    std::fprintf(stderr, "rolldem: gnuplot failed or is missing: %s not drawn (the script is %s)\n",
                 png.c_str(), gp.c_str());
  std::printf("[bench] %zu rows in %.0f s (small cases: Serial, 1 thread; retaining wall: %d "
              "thread(s)); wrote %s, %s/error_vs_time.md, %s\n",
              rows.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), threads,
              csv.c_str(), c.out.c_str(), png.c_str());
  for (const auto& r : rows)
    if (r.is_default && !r.on_front)
      std::printf("[bench] note: the default of \"%s\" is not on its front\n", r.case_name.c_str());
  check_presets(rows, c.quick || !c.wall);
  return 0;
}

} // namespace rolldem
