//! What `rolldem run --ensemble N` writes beside a variant's runs: the members' mean P curve
//! (ensemble_series.csv) and their peak statistics (ensemble.csv, one row), from each member's
//! series.csv. The member runs themselves are ordinary runs (app/run_driver.cpp).
#pragma once
#include "scene/scene.hpp"

#include <string>
#include <vector>

namespace rolldem {

//! The header of ensemble.csv (one row per variant; scripts/main.sh joins the variants' rows).
inline constexpr const char* kEnsembleColumns =
    "variant,model,psi_deg,wall_speed,packs,peak_mean,peak_sd,peak_displacement_mean,jitter_m,"
    "members";

//! One ensemble.csv row: the variant, its particles' rolling model and angle, the pushed wall's
//! speed, the peak statistics, and where the members' packs came from: "jittered" copies of
//! the saved pack (by up to `jitter` m) or "independent" deposits (jitter 0).
struct EnsembleStats;
std::string ensemble_row(const scene::Scene& variant_scene, const std::vector<scene::Stage>& stages,
                         const std::string& variant, const EnsembleStats& stats, double jitter,
                         bool independent);

//! Reads the members' series.csv (member_dirs[0] is the saved pack's run) and writes
//! dir/ensemble_series.csv and dir/ensemble.csv; prints the peak's mean and sd.
void write_ensemble_outputs(const scene::Scene& variant_scene,
                            const std::vector<scene::Stage>& stages, const std::string& variant,
                            const std::vector<std::string>& member_dirs, double jitter,
                            bool independent, const std::string& dir);

} // namespace rolldem
