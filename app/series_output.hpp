//! series.csv of a run: the columns (time, stage, kinetic energy, each wall's load, displacement
//! and eq. (6) pressure, the probes), the time of the next row, and the peak pressure of the
//! moved wall that summary.json reports.
#pragma once
#include "app/profiling_region.hpp"
#include "app/run_checkpoint.hpp"
#include "app/series_writer.hpp"
#include "kernels/simulation.hpp"
#include "kernels/view_element.hpp"
#include "scene/scene.hpp"
#include "setup/stage_physics.hpp"
#include <optional>

#include <algorithm>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace rolldem {

template <class ExecSpace, class P = DoublePrecision>
class SeriesOutput {
public:
  SeriesOutput(const Simulation<ExecSpace, P>& sim, const scene::Scene& scene)
      : scene_(scene), every_(scene.output.every) {
    for (int w = 0; w < sim.walls().n; ++w)
      start_points_.push_back(sim.walls().w[w].point);
    columns_ = {"t", "stage", "kinetic_energy"};
    for (const auto& w : scene.walls)
      for (const char* q : {"fx", "fy", "fz", "hc", "contacts", "disp", "P"})
        columns_.push_back(w.name + "." + q);
    for (const auto& pr : scene.probes)
      for (const auto& f : pr.fields) {
        columns_.push_back(pr.name + "." + f);
        probes_.push_back({pr.particle, f.size() == 1 ? 'x' : f[0], f.back() - 'x'});
      }
  }

  //! A new series.csv with its header.
  void create(const std::string& path) { writer_ = std::make_unique<SeriesWriter>(path, columns_); }

  //! True when the step about to be taken ends at or after the next row's time (the first row
  //! is at the start of the first stage).
  bool due_after_step(const Simulation<ExecSpace, P>& sim) const {
    return sim.time() + sim.dt() >= next_ - 1e-12;
  }
  bool due_now(const Simulation<ExecSpace, P>& sim) {
    if (next_ < 0)
      next_ = sim.time();
    return sim.time() >= next_ - 1e-12;
  }

  //! The pressure of `wall` is tracked for its peak from now on (a push starts).
  void track_wall(int wall) {
    moved_wall_ = wall;
    peak_pressure_ = 0;
  }
  int moved_wall() const { return moved_wall_; }
  double peak_pressure() const { return summary_peak_; }
  double peak_displacement() const { return summary_peak_displacement_; }

  //! Writes the row of the current state (the last step recorded loads); returns its kinetic
  //! energy.
  double write_row(const Simulation<ExecSpace, P>& sim, int stage) {
    const ProfilingRegion region("rolldem::output_row");
    const double ke = sim.kinetic_energy();
    std::vector<double> row = {sim.time(), static_cast<double>(stage), ke};
    const auto loads = sim.wall_loads();
    for (size_t w = 0; w < loads.size(); ++w) {
      const auto& l = loads[w];
      const Vec3 n = sim.walls().w[w].normal;
      const double disp = dot(sim.walls().w[w].point - start_points_[w], n);
      const double pressure = wall_pressure(l, n);
      row.insert(row.end(), {l.force.x, l.force.y, l.force.z, l.max_contact_z,
                             static_cast<double>(l.contacts), disp, pressure});
      if (static_cast<int>(w) == moved_wall_ && pressure > peak_pressure_) {
        peak_pressure_ = pressure;
        summary_peak_ = pressure;
        summary_peak_displacement_ = disp;
      }
    }
    // Several ranks: a probed particle may be another rank's; read the gathered system (one
    // gather per row, of scenes with probes: a few particles).
    std::optional<typename Simulation<ExecSpace, P>::Particles> whole;
    if (sim.link() && !probes_.empty())
      whole = sim.whole_particles();
    for (const auto& pc : probes_) {
      const int i = whole ? index_in(*whole, pc.particle_name) : index_of(sim, pc.particle_name);
      const auto& p = whole ? *whole : sim.particles();
      switch (pc.quantity) {
      case 'v':
        row.push_back(view_element(p.v, i, pc.component));
        break;
      case 'w':
        row.push_back(view_element(p.omega, i, pc.component));
        break;
      case 'f':
        row.push_back(view_element(p.force, i, pc.component));
        break;
      default: { // the unwrapped position along a periodic axis (no jump at the faces)
        const PeriodicBox& box = sim.periodic_box();
        double x = view_element(p.x, i, pc.component);
        if (box.along(pc.component))
          x += view_element(p.image, i, pc.component) *
               static_cast<double>(static_cast<typename P::state>(box.length[pc.component]));
        row.push_back(x);
        break;
      }
      }
    }
    writer_->write_row(row);
    next_ = std::max(next_ + every_, sim.time() + 0.5 * sim.dt());
    return ke;
  }

  //! Checkpoints: the row schedule, the peaks and the file's length.
  void save(RunState& s) const {
    s.next_output = next_;
    s.moved_wall = moved_wall_;
    s.peak_pressure = peak_pressure_;
    s.summary_peak_pressure = summary_peak_;
    s.summary_peak_displacement = summary_peak_displacement_;
    s.series_bytes = writer_->bytes();
    s.series_rows = writer_->rows();
    s.series_hash = writer_->hash();
  }
  //! Continues `path` after the rows the checkpoint recorded.
  void restore(const RunState& s, const std::string& path) {
    next_ = s.next_output;
    moved_wall_ = s.moved_wall;
    peak_pressure_ = s.peak_pressure;
    summary_peak_ = s.summary_peak_pressure;
    summary_peak_displacement_ = s.summary_peak_displacement;
    writer_ = std::make_unique<SeriesWriter>(path, columns_, s.series_bytes, s.series_rows,
                                             s.series_hash);
  }

private:
  struct ProbeColumn {
    std::string particle_name;
    char quantity; // 'x' position, 'v' velocity, 'w' angular velocity, 'f' force
    int component;
  };

  // Index of a named particle in gathered Views (id order, ids ascending).
  template <class Particles>
  int index_in(const Particles& p, const std::string& name) const {
    const auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.id);
    for (int i = 0; i < p.n; ++i)
      if (scene_.particles[id(i)].name == name)
        return i;
    throw std::runtime_error("probe particle \"" + name + "\" was removed");
  }

  // Current index of a named particle (indices change when particles are removed or sorted).
  int index_of(const Simulation<ExecSpace, P>& sim, const std::string& name) {
    if (sim.layout_version() != cached_layout_) {
      names_.clear();
      const auto index = sim.index_of_ids();
      for (size_t id = 0; id < index.size(); ++id)
        if (index[id] >= 0 && !scene_.particles[id].name.empty())
          names_[scene_.particles[id].name] = index[id];
      cached_layout_ = sim.layout_version();
    }
    auto it = names_.find(name);
    if (it == names_.end())
      throw std::runtime_error("probe particle \"" + name + "\" was removed");
    return it->second;
  }

  const scene::Scene& scene_;
  double every_;
  std::vector<std::string> columns_;
  std::vector<ProbeColumn> probes_;
  std::vector<Vec3> start_points_;
  std::unique_ptr<SeriesWriter> writer_;
  double next_ = -1;
  int moved_wall_ = -1;
  double peak_pressure_ = 0; // of the current push
  double summary_peak_ = 0, summary_peak_displacement_ = 0;
  std::map<std::string, int> names_;
  long cached_layout_ = -1;
};

} // namespace rolldem
