#include "sweep_table.hpp"

#include "pareto_front.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace rolldem::validation {

std::vector<std::string> case_names(const std::vector<SweepRow>& rows) {
  std::vector<std::string> names;
  for (const auto& r : rows)
    if (std::find(names.begin(), names.end(), r.case_name) == names.end())
      names.push_back(r.case_name);
  return names;
}

void mark_fronts(std::vector<SweepRow>& rows) {
  for (const std::string& name : case_names(rows)) {
    std::vector<size_t> index;
    std::vector<FrontPoint> points;
    double floor = 0, tolerance = 0;
    for (size_t k = 0; k < rows.size(); ++k)
      if (rows[k].case_name == name) {
        index.push_back(k);
        points.push_back({rows[k].run_seconds, rows[k].error});
        floor = std::max(floor, rows[k].noise_floor);
        tolerance = std::max(tolerance, rows[k].time_tolerance);
      }
    const std::vector<bool> on = pareto_front(points, floor, tolerance);
    for (size_t k = 0; k < index.size(); ++k)
      rows[index[k]].on_front = on[k];
  }
}

namespace {

std::string num(double v, const char* f = "%.6g") {
  if (std::isnan(v))
    return "";
  if (std::isinf(v))
    return "inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

} // namespace

std::string sweep_csv(const std::vector<SweepRow>& rows) {
  std::ostringstream o;
  o << "case,dt_fraction,precision,skin,stiffness_scale,run_seconds,error,peak_error,"
       "noise_floor,within_noise,time_tolerance,is_default,on_front,packs\n";
  for (const auto& r : rows)
    o << '"' << r.case_name << "\"," << num(r.dt_fraction) << ',' << r.precision << ','
      << num(r.skin) << ',' << num(r.stiffness_scale) << ',' << num(r.run_seconds) << ','
      << num(std::isfinite(r.error) ? r.error : HUGE_VAL) << ',' << num(r.peak_error) << ','
      << num(r.noise_floor) << ',' << (r.within_noise() ? 1 : 0) << ',' << num(r.time_tolerance)
      << ',' << (r.is_default ? 1 : 0) << ',' << (r.on_front ? 1 : 0) << ',' << r.packs << '\n';
  return o.str();
}

std::string sweep_markdown(const std::vector<SweepRow>& rows) {
  std::ostringstream o;
  o << "| case | dt / t_R | precision | skin / r_min | stiffness | run [s] | error | peak P "
       "error | front |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    const std::string b = r.is_default ? "**" : "";
    std::string err = num(std::isfinite(r.error) ? r.error : HUGE_VAL, "%.2e");
    if (r.within_noise())
      err += " (within noise " + num(r.noise_floor, "%.1e") + ")";
    o << "| " << b << r.case_name << (r.is_default ? " (default)" : "") << b << " | "
      << num(r.dt_fraction, "%.2f") << " | " << r.precision << " | " << num(r.skin, "%.2f") << " | "
      << num(r.stiffness_scale, "%g") << " | " << num(r.run_seconds, "%.3g") << " | " << b << err
      << b << " | " << num(r.peak_error, "%.2e") << " | " << (r.on_front ? "yes" : "") << " |\n";
  }
  return o.str();
}

std::string sweep_gnuplot(const std::vector<SweepRow>& rows, const std::string& png) {
  const auto names = case_names(rows);
  const int n = static_cast<int>(names.size());
  const int cols = std::min(n, 2), lines = (n + cols - 1) / std::max(cols, 1);
  std::ostringstream g;
  // The points as inline data blocks, one set per case: all settings, the front in order of run
  // time, the default.
  for (int c = 0; c < n; ++c) {
    double floor = 0;
    std::vector<const SweepRow*> mine;
    for (const auto& r : rows)
      if (r.case_name == names[c]) {
        mine.push_back(&r);
        floor = std::max(floor, r.noise_floor);
      }
    // An error at rounding level (the reference against itself, ~1e-19 after interpolation)
    // is drawn at the floor, or at 1e-16 where there is none: a log axis cannot show 0.
    auto y = [&](double e) { return e > 1e-14 ? e : floor > 0 ? floor : 1e-16; };
    g << "$all" << c << " << EOD\n";
    for (const SweepRow* r : mine)
      if (std::isfinite(r->error))
        g << num(r->run_seconds) << ' ' << num(y(r->error)) << '\n';
    g << "EOD\n$front" << c << " << EOD\n";
    std::vector<const SweepRow*> front;
    for (const SweepRow* r : mine)
      if (r->on_front)
        front.push_back(r);
    std::sort(front.begin(), front.end(),
              [](const SweepRow* a, const SweepRow* b) { return a->run_seconds < b->run_seconds; });
    for (const SweepRow* r : front)
      g << num(r->run_seconds) << ' ' << num(y(r->error)) << '\n';
    g << "EOD\n$default" << c << " << EOD\n";
    for (const SweepRow* r : mine)
      if (r->is_default && std::isfinite(r->error))
        g << num(r->run_seconds) << ' ' << num(y(r->error)) << '\n';
    g << "EOD\n";
  }
  g << "set terminal pngcairo size " << 620 * cols << "," << 480 * lines
    << " font \"DejaVu Sans,11\"\nset output \"" << png << "\"\n"
    << "set logscale xy\nset grid\nset key below\n"
    << "set xlabel \"run time [s]\"\nset ylabel \"error\"\n"
    << "set multiplot layout " << lines << "," << cols
    << " title \"rolldem: run time against error (one point per setting)\"\n";
  for (int c = 0; c < n; ++c) {
    double floor = 0;
    const SweepRow* def = nullptr;
    for (const auto& r : rows)
      if (r.case_name == names[c]) {
        floor = std::max(floor, r.noise_floor);
        if (r.is_default)
          def = &r;
      }
    char label[160] = "default";
    if (def)
      std::snprintf(label, sizeof label,
                    "default: dt %.2f t_{R}, skin %.2f r_{min}, stiffness x%g, %s",
                    def->dt_fraction, def->skin, def->stiffness_scale, def->precision.c_str());
    g << "set title \"" << names[c] << "\"\n"
      << "plot $all" << c << " with points pt 7 ps 0.8 lc rgb \"#7f7f7f\" title \"settings\", \\\n"
      << "  $front" << c
      << " with linespoints lw 2 pt 7 ps 1 lc rgb \"#1f77b4\" title \"front\", \\\n"
      << "  $default" << c << " with points pt 6 ps 3 lw 2 lc rgb \"#d62728\" title \"" << label
      << "\"";
    if (floor > 0)
      g << ", \\\n  " << num(floor)
        << " with lines dt 2 lw 1.5 lc rgb \"#2ca02c\" title \"noise floor " << num(floor, "%.1e")
        << "\"";
    g << "\n";
  }
  g << "unset multiplot\n";
  return g.str();
}

} // namespace rolldem::validation
