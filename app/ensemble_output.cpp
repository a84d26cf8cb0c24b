#include "ensemble_output.hpp"

#include "atomic_file.hpp"
#include "pressure_series.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace rolldem {

namespace {

// The stage that pushes a wall (the last one), or nullptr.
const scene::Stage* push_stage(const std::vector<scene::Stage>& stages) {
  const scene::Stage* s = nullptr;
  for (const auto& st : stages)
    if (!st.move_wall.empty())
      s = &st;
  return s;
}

const char* model_name(scene::RollingModel m) {
  return m == scene::RollingModel::Cdt ? "cdt" : m == scene::RollingModel::Epsd ? "epsd" : "none";
}

} // namespace

std::string ensemble_row(const scene::Scene& sv, const std::vector<scene::Stage>& stages,
                         const std::string& variant, const EnsembleStats& stats, double jitter,
                         bool independent) {
  const scene::Material* mat = nullptr;
  if (!sv.particles.empty())
    for (const auto& m : sv.materials)
      if (m.name == sv.particles[0].material)
        mat = &m;
  const scene::Stage* push = push_stage(stages);
  const auto& v = push ? push->wall_velocity : scene::Vec3d{0, 0, 0};
  std::ostringstream o;
  o.precision(10);
  o << variant << ',' << (mat ? model_name(mat->rolling_model) : "none") << ','
    << (mat ? mat->rolling_angle_deg : 0.0) << ','
    << std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) << ',' << stats.packs << ','
    << stats.peak_mean << ',' << stats.peak_sd << ',' << stats.peak_displacement_mean << ','
    << (independent ? 0.0 : jitter) << ',' << (independent ? "independent" : "jittered");
  return o.str();
}

void write_ensemble_outputs(const scene::Scene& sv, const std::vector<scene::Stage>& stages,
                            const std::string& variant, const std::vector<std::string>& member_dirs,
                            double jitter, bool independent, const std::string& dir) {
  const scene::Stage* push = push_stage(stages);
  if (!push) {
    std::fprintf(stderr,
                 "rolldem: %s: no stage moves a wall, so the ensemble has no P(t) to "
                 "average\n",
                 variant.c_str());
    return;
  }
  std::vector<PressureSeries> members;
  for (const auto& d : member_dirs)
    members.push_back(read_pressure_series(d + "/series.csv", push->move_wall));
  const EnsembleStats stats = ensemble_stats(members);
  write_file_atomic(dir + "/ensemble_series.csv",
                    ensemble_curve_csv(ensemble_curve(members), static_cast<int>(members.size())));
  write_file_atomic(dir + "/ensemble.csv",
                    std::string(kEnsembleColumns) + "\n" +
                        ensemble_row(sv, stages, variant, stats, jitter, independent) + "\n");
  char how[64];
  if (independent)
    std::snprintf(how, sizeof how, "independently deposited packs");
  else
    std::snprintf(how, sizeof how, "packs jittered by %g m", jitter);
  std::fprintf(stderr,
               "rolldem: %s: peak P %.2f +- %.2f N/m (mean +- sd over %d %s), at %.3f mm of wall "
               "travel on average; %s/ensemble.csv\n",
               variant.c_str(), stats.peak_mean, stats.peak_sd, stats.packs, how,
               1e3 * stats.peak_displacement_mean, dir.c_str());
}

} // namespace rolldem
