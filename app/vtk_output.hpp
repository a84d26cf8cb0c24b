// VTK output of a run ([output] vtk_every): every vtk_every seconds of simulated time,
// <dir>/vtk/particles_<NNNNN>.vtp and, with walls, <dir>/vtk/walls_<NNNNN>.vtp, then
// <dir>/particles.pvd and <dir>/walls.pvd listing every frame so far with its time (ParaView
// opens the .pvd as one time series). Each file is written atomically, the frame's .vtp files
// before the .pvd files, so a run stopped at any moment leaves .pvd files that name only
// complete frames. The schedule follows the PNG frames' (app/frame_writer.hpp).
#pragma once
#include "app/atomic_file.hpp"
#include "app/profiling_region.hpp"
#include "app/vtk_collection.hpp"
#include "app/vtk_frame.hpp"
#include "render/simulation_frame.hpp"
#include "scene/scene.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace rolldem {

template <class Sim>
class VtkOutput {
public:
  // writes = false: another rank of an MPI run writes; this one takes part in the gathers.
  VtkOutput(const Sim& sim, const scene::Scene& scene, const std::string& dir, bool writes = true)
      : dir_(dir), every_(scene.output.vtk_every), frame_(scene.render.settings.layers),
        writes_(writes) {
    if (every_ <= 0)
      return;
    if (writes_)
      std::filesystem::create_directories(dir_ + "/vtk");
    // Walls are clipped to the box the PNG frames are fitted to (the initial particles' extent,
    // with head room above) grown to hold the walls' points: a floor under the lowest sphere
    // would miss the particles' box. Fixed for the run, so a polygon only moves with its wall.
    render::frame_box(sim, lo_, hi_);
    for (int w = 0; w < sim.walls().n; ++w) {
      const auto& p = sim.walls().w[w].point;
      const double q[3] = {p.x, p.y, p.z};
      for (int d = 0; d < 3; ++d) {
        lo_[d] = std::min(lo_[d], q[d]);
        hi_[d] = std::max(hi_[d], q[d]);
      }
    }
    next_ = sim.time();
  }

  bool enabled() const { return every_ > 0; }
  // True when the step that ended at time t should produce a frame.
  bool due(double t) const { return enabled() && t >= next_ - 1e-12; }

  void write(const Sim& sim) {
    const ProfilingRegion region("rolldem::vtk_frame");
    char name[64];
    std::snprintf(name, sizeof name, "vtk/particles_%05d.vtp", static_cast<int>(times_.size()));
    const vtk::PolyData particles = frame_.particles(sim); // collective on several ranks
    if (!writes_) {
      times_.push_back(sim.time());
      next_ = std::max(next_ + every_, sim.time() + 0.5 * sim.dt());
      return;
    }
    write_vtp(name, particles);
    if (sim.walls().n > 0) {
      std::snprintf(name, sizeof name, "vtk/walls_%05d.vtp", static_cast<int>(times_.size()));
      write_vtp(name, VtkFrame<Sim>::walls(sim, lo_, hi_));
    }
    times_.push_back(sim.time());
    write_collections(sim.walls().n > 0);
    next_ = std::max(next_ + every_, sim.time() + 0.5 * sim.dt());
  }

  int frames() const { return static_cast<int>(times_.size()); }
  // For checkpoints: the next frame's time and the times of the frames so far. A resumed run
  // rewrites the .pvd files without the frames written after the checkpoint (it writes them
  // again) and continues the numbering.
  double next_time() const { return next_; }
  const std::vector<double>& times() const { return times_; }
  // Before restore(): the .pvd files and the frames they will list are as the checkpoint
  // recorded them (vtk::check_collection); throws checkpoint::Error, changing nothing.
  void check_resumable(const Sim& sim, const std::vector<double>& times) const {
    if (!enabled())
      return;
    const auto [particles, wall_frames] = entries(times);
    vtk::check_collection(dir_ + "/particles.pvd", particles);
    if (sim.walls().n > 0)
      vtk::check_collection(dir_ + "/walls.pvd", wall_frames);
  }
  void restore(const Sim& sim, double next_time, const std::vector<double>& times) {
    next_ = next_time;
    times_ = times;
    if (enabled())
      write_collections(sim.walls().n > 0);
  }

private:
  void write_vtp(const char* name, const vtk::PolyData& data) const {
    write_file_atomic(dir_ + "/" + name,
                      [&](std::ostream& out) { vtk::write_polydata(out, data); });
  }

  // The .pvd files' entries for frames at `times`: particles', walls'.
  static std::pair<std::vector<vtk::CollectionEntry>, std::vector<vtk::CollectionEntry>>
  entries(const std::vector<double>& times) {
    std::vector<vtk::CollectionEntry> particles, wall_frames;
    char name[64];
    for (size_t k = 0; k < times.size(); ++k) {
      std::snprintf(name, sizeof name, "vtk/particles_%05d.vtp", static_cast<int>(k));
      particles.push_back({times[k], name});
      std::snprintf(name, sizeof name, "vtk/walls_%05d.vtp", static_cast<int>(k));
      wall_frames.push_back({times[k], name});
    }
    return {particles, wall_frames};
  }

  void write_collections(bool walls) const {
    const auto [particles, wall_frames] = entries(times_);
    vtk::write_collection(dir_ + "/particles.pvd", particles);
    if (walls)
      vtk::write_collection(dir_ + "/walls.pvd", wall_frames);
  }

  std::string dir_;
  double every_ = 0, next_ = 0;
  VtkFrame<Sim> frame_;
  bool writes_ = true;
  std::array<double, 3> lo_{}, hi_{};
  std::vector<double> times_; // of the frames written, in order
};

} // namespace rolldem
