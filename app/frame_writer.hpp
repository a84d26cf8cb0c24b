// PNG frames of a run ([render] section): every `every` seconds of simulated time, into
// <dir>/frames/<field>_<NNNNN>.png. The renderer is created only if the scene asks for frames,
// and it renders only on steps that write one.
#pragma once
#include "kernels/simulation.hpp"
#include "profiling_region.hpp"
#include "render/renderer.hpp"
#include "render/simulation_frame.hpp"
#include "scene/scene.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

namespace rolldem {

template <class ExecSpace, class P = DoublePrecision>
class FrameWriter {
public:
  // draw = false: another rank of an MPI run draws; this one only takes part in the gathers
  // (every rank keeps the same schedule).
  FrameWriter(const Simulation<ExecSpace, P>& sim, const scene::RenderSection& section,
              const std::string& dir, bool draw = true)
      : dir_(dir + "/frames") {
    if (!section.enabled)
      return;
    enabled_ = true;
    std::array<double, 3> lo, hi;
    render::frame_box(sim, lo, hi); // collective with a link
    if (draw) {
      renderer_ =
          std::make_unique<render::Renderer>(section.settings, lo, hi, render::wall_planes(sim));
      std::filesystem::create_directories(dir_);
    }
    every_ = section.every;
    next_ = sim.time();
  }

  bool enabled() const { return enabled_; }
  // True when the step about to end at time t should produce a frame.
  bool due(double t) const { return enabled_ && t >= next_ - 1e-12; }

  void write(const Simulation<ExecSpace, P>& sim) {
    const ProfilingRegion region("rolldem::render_frame");
    if (sim.link()) { // several ranks: the whole system, gathered (every rank takes part)
      const auto whole = sim.whole_particles();
      if (renderer_)
        draw(sim, whole);
      else
        ++index_;
    } else {
      draw(sim, sim.particles());
    }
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
  template <class Particles>
  void draw(const Simulation<ExecSpace, P>& sim, const Particles& p) {
    renderer_->set_walls(render::wall_planes(sim));
    const auto& image = renderer_->render_frame(p, sim.time(), sim.periodic_box());
    char name[64];
    std::snprintf(name, sizeof name, "/%s_%05d.png", renderer_->field().key.c_str(), index_++);
    render::write_png(dir_ + name, image);
  }

  std::string dir_;
  bool enabled_ = false;
  std::unique_ptr<render::Renderer> renderer_;
  double every_ = 0, next_ = 0;
  int index_ = 0;
};

// One still image of the current state coloured by `field` with `colormap` (e.g. the paper's
// Fig. 3: "layers"; Fig. 4: "uz" in gray), with the scene's camera settings.
template <class ExecSpace, class P = DoublePrecision>
void write_still(const Simulation<ExecSpace, P>& sim, const scene::RenderSection& section,
                 render::Field field, render::Colormap colormap, const std::string& path,
                 bool draw = true) {
  render::RenderSettings settings = section.settings;
  settings.field = field;
  settings.colormap = colormap;
  settings.range.reset();
  std::array<double, 3> lo, hi;
  render::frame_box(sim, lo, hi); // collective with a link
  if (!sim.link()) {
    render::Renderer r(settings, lo, hi, render::wall_planes(sim));
    render::write_png(path, r.render_frame(sim.particles(), sim.time(), sim.periodic_box()));
    return;
  }
  const auto whole = sim.whole_particles();
  if (!draw) // another rank draws
    return;
  render::Renderer r(settings, lo, hi, render::wall_planes(sim));
  render::write_png(path, r.render_frame(whole, sim.time(), sim.periodic_box()));
}

// [[render.stills]] of the current state into `dir`, "{variant}" in their names replaced by
// `variant` (the paper's Figs. 3 and 4 in examples/retaining_wall.toml).
template <class ExecSpace, class P = DoublePrecision>
void write_stills(const Simulation<ExecSpace, P>& sim, const scene::RenderSection& section,
                  const std::string& dir, const std::string& variant, bool draw = true) {
  for (const scene::Still& still : section.stills) {
    std::string file = still.file;
    const std::string placeholder = "{variant}";
    for (size_t at = 0; (at = file.find(placeholder, at)) != std::string::npos;
         at += variant.size())
      file.replace(at, placeholder.size(), variant);
    write_still(sim, section, still.field, still.colormap, dir + "/" + file, draw);
  }
}

} // namespace rolldem
