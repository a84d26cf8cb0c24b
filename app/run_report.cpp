#include "app/run_report.hpp"

#include "scene/generate_particles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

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

std::optional<scene::SizeReport> generated_size_report(const scene::Scene& scene) {
  const scene::Generate& g = scene.generate;
  if (!g.enabled)
    return std::nullopt;
  const scene::GeneratedCloud cloud = scene::generate_cloud(g);
  const std::size_t first = g.first_particle;
  if (scene.particles.size() < first + cloud.particles.size())
    return std::nullopt;
  for (std::size_t k = 0; k < cloud.particles.size(); ++k) {
    const scene::Particle &p = scene.particles[first + k], &q = cloud.particles[k];
    if (p.radius != q.radius || p.position != q.position || p.material != q.material)
      return std::nullopt;
  }
  return scene::size_report(g, cloud);
}

std::string size_report_json(const scene::SizeReport& r) {
  auto pair = [](double requested, double generated) {
    return "{\"requested\": " + num("%.6g", requested) +
           ", \"generated\": " + num("%.6g", generated) + "}";
  };
  auto percentiles = [](double d10, double d50, double d90) {
    return "\"d10_by_mass_m\": " + num("%.6g", d10) + ", \"d50_by_mass_m\": " + num("%.6g", d50) +
           ", \"d90_by_mass_m\": " + num("%.6g", d90);
  };
  std::ostringstream js;
  js << "{\n    \"count\": " << r.count << ",\n    \"fractions\": \""
     << scene::basis_name(r.fractions) << "\",\n    " << percentiles(r.d10, r.d50, r.d90)
     << ",\n    \"components\": [";
  for (std::size_t c = 0; c < r.components.size(); ++c) {
    const scene::SizeReport::Component& k = r.components[c];
    js << (c ? "," : "") << "\n      {\"name\": " << json_string(k.name)
       << ", \"material\": " << json_string(k.material) << ", \"distribution\": \""
       << scene::distribution_name(k.distribution) << "\", \"basis\": \""
       << scene::basis_name(k.basis) << "\", \"count\": " << k.count
       << ",\n       \"number_fraction\": "
       << pair(k.requested_number_fraction, k.generated_number_fraction)
       << ",\n       \"mass_fraction\": "
       << pair(k.requested_mass_fraction, k.generated_mass_fraction)
       << ",\n       \"mean_d_m\": " << pair(k.requested_mean, k.generated_mean)
       << ", \"sd_d_m\": " << pair(k.requested_sd, k.generated_sd) << ",\n       "
       << percentiles(k.d10, k.d50, k.d90) << "}";
  }
  js << "\n    ]\n  }";
  return js.str();
}

void print_size_report(const scene::SizeReport& r) {
  std::fprintf(stderr,
               "rolldem: [generate] %ld spheres, fractions by %s; d10, d50, d90 by mass %.4g, "
               "%.4g, %.4g mm; generated (requested):\n",
               r.count, scene::basis_name(r.fractions), 1e3 * r.d10, 1e3 * r.d50, 1e3 * r.d90);
  for (const scene::SizeReport::Component& k : r.components)
    std::fprintf(stderr,
                 "  %s (%s, %s by %s): %ld spheres, number fraction %.4f (%.4f), mass fraction "
                 "%.4f (%.4f), d by %s: mean %.4g (%.4g) mm, sd %.3g (%.3g) mm\n",
                 k.name.c_str(), k.material.c_str(), scene::distribution_name(k.distribution),
                 scene::basis_name(k.basis), k.count, k.generated_number_fraction,
                 k.requested_number_fraction, k.generated_mass_fraction, k.requested_mass_fraction,
                 scene::basis_name(k.basis), 1e3 * k.generated_mean, 1e3 * k.requested_mean,
                 1e3 * k.generated_sd, 1e3 * k.requested_sd);
}

} // namespace rolldem
