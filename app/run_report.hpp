//! What a run reports about its pack: bulk statistics, the inertial number of a push and the
//! Rankine passive reference (eq. (2)), plus the small formatting helpers of summary.json.
#pragma once
#include "scene/scene.hpp"
#include "scene/size_distribution.hpp"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace rolldem {

//! printf-style formatting of one number ("%.6g" etc.).
std::string num(const char* format, double value);
//! A JSON string literal (names come from scene files and may hold quotes or backslashes).
std::string json_string(const std::string& s);

//! Bulk properties of a pack, for the inertial number and the Rankine reference.
struct PackStats {
  int particles = 0;
  double mass = 0, height = 0, width = 0, bulk_density = 0, mean_diameter = 0, sum_m_d = 0;
};
PackStats pack_stats(const std::vector<scene::Particle>& ps, const scene::Scene& scene);

//! Inertial number I = gamma_dot d / sqrt(p / rho_s) of a wall pushing at `speed`: shear rate
//! V / h, p = rho_bulk g h / 2, rho_s the first particle's material density.
double inertial_number(const PackStats& stats, double speed, double g, const scene::Scene& scene);

//! summary.json entries of a saved pack (pack_* and the Rankine passive reference, eq. (2),
//! for the particles' friction angle, also in eq. (6) units for a box of this width:
//! P6 = (1/2 rho g H^2 Kp) width / H), and the one-line report printed for it.
void report_pack(const std::string& stage, const std::string& path,
                 const std::vector<scene::Particle>& particles, const scene::Scene& scene,
                 std::map<std::string, std::string>& summary);

//! The [generate] cloud's sizes against the requested distribution, when the run starts from
//! that cloud (the scene's particles at generate.first_particle are the cloud again); nullopt
//! without [generate] or for a run from a pack (a variant, a jittered ensemble member).
std::optional<scene::SizeReport> generated_size_report(const scene::Scene& scene);
//! summary.json's "generated_sizes" value: a JSON object, indented for its place at depth 1.
std::string size_report_json(const scene::SizeReport& report);
//! What `rolldem run` prints of it: one line for the deposit, one per component.
void print_size_report(const scene::SizeReport& report);

} // namespace rolldem
