// PNG frames of a run ([render] section): every `every` seconds of simulated time, into
// <dir>/frames/<field>_<NNNNN>.png. The renderer is created only if the scene asks for frames,
// and it renders only on steps that write one.
#pragma once
#include "kernels/simulation.hpp"
#include "profiling_region.hpp"
#include "render/renderer.hpp"
#include "scene/scene.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

namespace rolldem {

// The box a camera is fitted to: the particles' extent at the start, with head room above for
// material that heaves up during a run.
template <class ExecSpace>
void render_box(const Simulation<ExecSpace>& sim, scene::Vec3d& lo, scene::Vec3d& hi) {
  lo = {1e300, 1e300, 1e300};
  hi = {-1e300, -1e300, -1e300};
  for (const auto& p : sim.snapshot())
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], p.position[d] - p.radius);
      hi[d] = std::max(hi[d], p.position[d] + p.radius);
    }
  hi[2] += 0.3 * (hi[2] - lo[2]);
}

// The scene's walls as the renderer draws them.
inline std::vector<render::WallPlane> wall_planes(const std::vector<scene::Wall>& walls) {
  std::vector<render::WallPlane> planes;
  planes.reserve(walls.size());
  for (const auto& w : walls) planes.push_back({w.point, w.normal});
  return planes;
}

// The walls where they are now (walls move during a run).
template <class ExecSpace>
std::vector<render::WallPlane> current_walls(const Simulation<ExecSpace>& sim) {
  std::vector<render::WallPlane> walls = wall_planes(sim.scene().walls);
  for (size_t w = 0; w < walls.size(); ++w) {
    const Vec3 p = sim.walls().w[w].point;
    walls[w].point = {p.x, p.y, p.z};
  }
  return walls;
}

template <class ExecSpace>
class FrameWriter {
public:
  FrameWriter(const Simulation<ExecSpace>& sim, const std::string& dir) : dir_(dir + "/frames") {
    const auto& section = sim.scene().render;
    if (!section.enabled) return;
    scene::Vec3d lo, hi;
    render_box(sim, lo, hi);
    renderer_ = std::make_unique<render::Renderer>(section.settings, lo, hi,
                                                   wall_planes(sim.scene().walls));
    std::filesystem::create_directories(dir_);
    every_ = section.every;
    next_ = sim.time();
  }

  bool enabled() const { return renderer_ != nullptr; }
  // True when the step about to end at time t should produce a frame.
  bool due(double t) const { return renderer_ && t >= next_ - 1e-12; }

  void write(const Simulation<ExecSpace>& sim) {
    const ProfilingRegion region("rolldem::render_frame");
    renderer_->set_walls(current_walls(sim));
    const auto image = renderer_->render_frame(sim.particles(), sim.time());
    char name[64];
    std::snprintf(name, sizeof name, "/%s_%05d.png", renderer_->field().key.c_str(), index_++);
    render::write_png(dir_ + name, image);
    next_ = std::max(next_ + every_, sim.time() + 0.5 * sim.dt());
  }

  int frames() const { return index_; }
  // For checkpoints: the next frame's time and number; a resumed run continues the numbering.
  double next_time() const { return next_; }
  void restore(double next_time, int index) {
    next_ = next_time;
    index_ = index;
  }

private:
  std::string dir_;
  std::unique_ptr<render::Renderer> renderer_;
  double every_ = 0, next_ = 0;
  int index_ = 0;
};

// One still image of the current state coloured by `field` with `colormap` (e.g. the paper's
// Fig. 3: "layers"; Fig. 4: "uz" in gray), with the scene's camera settings.
template <class ExecSpace>
void write_still(const Simulation<ExecSpace>& sim, render::Field field, render::Colormap colormap,
                 const std::string& path) {
  render::RenderSettings settings = sim.scene().render.settings;
  settings.field = field;
  settings.colormap = colormap;
  settings.range.reset();
  scene::Vec3d lo, hi;
  render_box(sim, lo, hi);
  render::Renderer r(settings, lo, hi, current_walls(sim));
  render::write_png(path, r.render_frame(sim.particles(), sim.time()));
}

// [[render.stills]] of the current state into `dir`, "{variant}" in their names replaced by
// `variant` (the paper's Figs. 3 and 4 in examples/retaining_wall.toml).
template <class ExecSpace>
void write_stills(const Simulation<ExecSpace>& sim, const std::string& dir,
                  const std::string& variant) {
  for (const scene::Still& still : sim.scene().render.stills) {
    std::string file = still.file;
    const std::string placeholder = "{variant}";
    for (size_t at = 0; (at = file.find(placeholder, at)) != std::string::npos; at += variant.size())
      file.replace(at, placeholder.size(), variant);
    write_still(sim, still.field, still.colormap, dir + "/" + file);
  }
}

}  // namespace rolldem
