#include "app/run_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rolldem {

std::string num(const char* format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\')
      out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

PackStats pack_stats(const std::vector<scene::Particle>& ps, const scene::Scene& scene) {
  PackStats s;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const auto& p : ps) {
    const auto& m = scene.materials[scene.material_index(p.material)];
    const double mass = m.density * 4.0 / 3.0 * M_PI * p.radius * p.radius * p.radius;
    s.mass += mass;
    s.sum_m_d += mass * 2 * p.radius;
    s.mean_diameter += 2 * p.radius;
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], p.position[d] - p.radius);
      hi[d] = std::max(hi[d], p.position[d] + p.radius);
    }
  }
  s.particles = static_cast<int>(ps.size());
  if (s.particles > 0) {
    s.mean_diameter /= s.particles;
    s.height = hi[2];
    s.width = hi[1] - lo[1];
    s.bulk_density = s.mass / ((hi[0] - lo[0]) * (hi[1] - lo[1]) * std::max(hi[2], 1e-300));
  }
  return s;
}

double inertial_number(const PackStats& stats, double speed, double g, const scene::Scene& scene) {
  const auto& m = scene.materials[scene.material_index(scene.particles[0].material)];
  const double p = stats.bulk_density * g * stats.height / 2;
  return speed / stats.height * stats.mean_diameter / std::sqrt(p / m.density);
}

void report_pack(const std::string& stage, const std::string& path,
                 const std::vector<scene::Particle>& particles, const scene::Scene& scene,
                 std::map<std::string, std::string>& summary) {
  const PackStats s = pack_stats(particles, scene);
  summary["pack_particles"] = num("%.0f", s.particles);
  summary["pack_mass_kg"] = num("%.6g", s.mass);
  summary["pack_height_m"] = num("%.6g", s.height);
  summary["pack_bulk_density"] = num("%.6g", s.bulk_density);
  const auto& m = scene.materials[scene.material_index(particles.front().material)];
  const double g = std::fabs(scene.simulation.gravity[2]);
  const double kp = std::pow(std::tan(M_PI / 4 + m.friction_angle_deg * M_PI / 360), 2);
  const double rankine = 0.5 * s.bulk_density * g * s.height * s.height * kp;
  summary["rankine_friction_angle_deg"] = num("%.6g", m.friction_angle_deg);
  summary["rankine_passive_N_per_m_width"] = num("%.6g", rankine);
  summary["rankine_passive_eq6"] = num("%.6g", rankine * s.width / s.height);
  summary["pack_width_m"] = num("%.6g", s.width);
  std::fprintf(
      stderr,
      "[%s] saved pack %s: %d particles, mass %.4f kg, height %.4f m, bulk density "
      "%.1f kg/m^3; Rankine passive (phi = %.0f deg): %.3f N per m of wall width = %.3f N/m "
      "in eq. (6) units for this %.4f m wide box\n",
      stage.c_str(), path.c_str(), s.particles, s.mass, s.height, s.bulk_density,
      m.friction_angle_deg, rankine, rankine * s.width / s.height, s.width);
}

} // namespace rolldem
