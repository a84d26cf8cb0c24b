// Runs a scene on one backend: the time loop, series.csv, probes, progress and summary.json.
#pragma once
#include "scene/scene.hpp"

#include <string>

namespace rolldem {

struct RunOptions {
  std::string out_dir;
  std::string backend;  // printed name
  int threads = 1;
  bool progress = true;
};

struct RunSummary {
  long steps = 0;
  int particles = 0;
  double dt = 0;
  double wall_seconds = 0;
  double ns_per_particle_step = 0;
};

template <class ExecSpace>
RunSummary run_scene(const scene::Scene& scene, const RunOptions& options);

}  // namespace rolldem
