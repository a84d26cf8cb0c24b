#include "pressure_series.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace rolldem {

namespace {

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string c;
  while (std::getline(ss, c, ','))
    cells.push_back(c);
  return cells;
}

double mean_of(const std::vector<double>& v) {
  double m = 0;
  for (double x : v)
    m += x / v.size();
  return m;
}

double sd_of(const std::vector<double>& v) {
  if (v.size() < 2)
    return 0;
  const double m = mean_of(v);
  double var = 0;
  for (double x : v)
    var += (x - m) * (x - m) / (v.size() - 1);
  return std::sqrt(var);
}

} // namespace

double PressureSeries::peak() const {
  return pressure.empty() ? std::nan("") : *std::max_element(pressure.begin(), pressure.end());
}

double PressureSeries::peak_displacement() const {
  if (pressure.empty())
    return std::nan("");
  return disp[std::max_element(pressure.begin(), pressure.end()) - pressure.begin()];
}

PressureSeries read_pressure_series(const std::string& path, const std::string& wall) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("no series " + path);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> head = cells_of(line);
  const auto col = [&](const std::string& name) {
    const auto it = std::find(head.begin(), head.end(), name);
    if (it == head.end())
      throw std::runtime_error(path + ": no column " + name);
    return static_cast<size_t>(it - head.begin());
  };
  const size_t cd = col(wall + ".disp"), cp = col(wall + ".P");
  PressureSeries p;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = cells_of(line);
    if (cells.size() <= std::max(cd, cp))
      continue;
    p.disp.push_back(std::stod(cells[cd]));
    p.pressure.push_back(std::stod(cells[cp]));
  }
  return p;
}

double pressure_at(const PressureSeries& s, double d) {
  const auto it = std::lower_bound(s.disp.begin(), s.disp.end(), d);
  if (it == s.disp.begin())
    return s.pressure.front();
  if (it == s.disp.end())
    return s.pressure.back();
  const size_t k = it - s.disp.begin();
  const double f = (d - s.disp[k - 1]) / (s.disp[k] - s.disp[k - 1]);
  return s.pressure[k - 1] + f * (s.pressure[k] - s.pressure[k - 1]);
}

double pressure_error(const PressureSeries& run, const PressureSeries& ref) {
  if (run.failed || run.pressure.empty())
    return HUGE_VAL;
  double d2 = 0, r2 = 0;
  for (size_t k = 0; k < run.disp.size(); ++k) {
    const double pr = pressure_at(ref, run.disp[k]);
    d2 += (run.pressure[k] - pr) * (run.pressure[k] - pr);
    r2 += pr * pr;
  }
  return r2 > 0 ? std::sqrt(d2 / r2) : HUGE_VAL;
}

EnsembleCurve ensemble_curve(const std::vector<PressureSeries>& members) {
  EnsembleCurve c;
  if (members.empty() || members[0].disp.empty())
    return c;
  double end = HUGE_VAL;
  for (const auto& m : members)
    end = std::min(end, m.disp.empty() ? -HUGE_VAL : m.disp.back());
  for (double d : members[0].disp) {
    if (d > end)
      break;
    std::vector<double> at;
    for (const auto& m : members)
      at.push_back(pressure_at(m, d));
    c.disp.push_back(d);
    c.mean.push_back(mean_of(at));
    c.sd.push_back(sd_of(at));
  }
  return c;
}

PressureSeries mean_series(const EnsembleCurve& c) {
  PressureSeries p;
  p.disp = c.disp;
  p.pressure = c.mean;
  return p;
}

double mean_curve_floor(const EnsembleCurve& c, int members) {
  double s2 = 0, m2 = 0;
  for (size_t k = 0; k < c.mean.size(); ++k) {
    s2 += c.sd[k] * c.sd[k];
    m2 += c.mean[k] * c.mean[k];
  }
  if (members < 2 || m2 <= 0)
    return HUGE_VAL; // one pack, or no curve: no spread to judge by
  return std::sqrt(2.0 / members) * std::sqrt(s2 / m2);
}

EnsembleStats ensemble_stats(const std::vector<PressureSeries>& members) {
  std::vector<double> peaks, at;
  for (const auto& m : members)
    if (!m.failed && !m.pressure.empty()) {
      peaks.push_back(m.peak());
      at.push_back(m.peak_displacement());
    }
  EnsembleStats s;
  s.packs = static_cast<int>(peaks.size());
  if (peaks.empty())
    return s;
  s.peak_mean = mean_of(peaks);
  s.peak_sd = sd_of(peaks);
  s.peak_displacement_mean = mean_of(at);
  return s;
}

std::string ensemble_curve_csv(const EnsembleCurve& c, int members) {
  std::ostringstream o;
  o.precision(10);
  o << "disp,P_mean,P_sd,members\n";
  for (size_t k = 0; k < c.disp.size(); ++k)
    o << c.disp[k] << ',' << c.mean[k] << ',' << c.sd[k] << ',' << members << '\n';
  return o.str();
}

} // namespace rolldem
