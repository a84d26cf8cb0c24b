//! profiles.csv of a run with [profiles] (docs/outputs.md): at every series.csv row, one row per
//! bin of the binned averages of kernels/profiles.hpp (solid fraction, density, mean velocity,
//! granular temperature, Love-Weber contact and kinetic stress). A scene without the section
//! writes no file and launches no kernel. The file is continued on --resume as series.csv is
//! (its length, rows and hash are in the run checkpoint).
#pragma once
#include "app/profiling_region.hpp"
#include "app/run_checkpoint.hpp"
#include "app/series_writer.hpp"
#include "kernels/profiles.hpp"
#include "kernels/simulation.hpp"
#include "scene/scene.hpp"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace rolldem {

//! The column names of profiles.csv for profiles along `axis` (0, 1, 2).
std::vector<std::string> profile_columns(int axis);
//! The values of one row (in profile_columns' order).
std::vector<double> profile_values(double time, int bin, const ProfileRow& row);

template <class ExecSpace, class P = DoublePrecision>
class ProfilesOutput {
public:
  //! The bins, fixed at the run's start (also when resuming: the runner is constructed from the
  //! scene's initial state first): lo and hi not given and without a domain box are the extent
  //! of the spheres then. Several ranks are refused (a SceneError): each rank holds a part.
  ProfilesOutput(const Simulation<ExecSpace, P>& sim, const scene::Scene& scene)
      : enabled_(scene.profiles.enabled) {
    if (!enabled_)
      return;
    const scene::ProfilesSection& s = scene.profiles;
    if (sim.link())
      throw scene::SceneError(scene.source +
                              ": [profiles] runs on one rank only (each rank holds a part of the "
                              "system); run without mpirun or leave [profiles] out");
    bins_.axis = s.axis;
    bins_.bins = s.bins;
    bins_.cross_section = s.cross_section;
    bins_.box = sim.periodic_box();
    std::array<real, 2> range{0, 0};
    if (!s.lo || !s.hi)
      range = particle_extent(sim.particles().x, sim.particles().radius, sim.n(), s.axis);
    bins_.lo = s.lo ? *s.lo : range[0];
    bins_.hi = s.hi ? *s.hi : range[1];
    if (!(bins_.hi > bins_.lo))
      throw scene::SceneError(scene.source + ": [profiles]: the bins' range along " +
                              std::string(1, "xyz"[s.axis]) +
                              " is empty (set profiles.lo and profiles.hi)");
    columns_ = profile_columns(s.axis);
  }

  bool enabled() const { return enabled_; }
  const ProfileBins& bins() const { return bins_; }

  //! A new profiles.csv with its header; without [profiles], an older run's file in the folder
  //! is removed (it would not be of this run).
  void create(const std::string& path) {
    if (enabled_) {
      writer_ = std::make_unique<SeriesWriter>(path, columns_);
    } else {
      std::error_code ec;
      std::filesystem::remove(path, ec);
    }
  }

  //! The rows of the current state, one per bin (with series.csv's row).
  void write_rows(const Simulation<ExecSpace, P>& sim) {
    if (!enabled_)
      return;
    const ProfilingRegion region("rolldem::profiles");
    const auto& p = sim.particles();
    const auto& nb = sim.neighbors();
    const auto sums =
        profile_sums(bins_, p.x, p.v, p.mass, p.radius, sim.n(), nb.index.owner, nb.cur.neighbors,
                     nb.cur.image, sim.slot_results().force, nb.pairs);
    for (int b = 0; b < bins_.bins; ++b)
      writer_->write_row(profile_values(sim.time(), b, profile_row(bins_, b, sums[b])));
  }

  //! Checkpoints: the file's length, rows and hash.
  void save(RunState& s) const {
    if (!enabled_)
      return;
    s.profiles_bytes = writer_->bytes();
    s.profiles_rows = writer_->rows();
    s.profiles_hash = writer_->hash();
  }
  //! Throws checkpoint::Error, the file unchanged, if `path` does not hold what the checkpoint
  //! recorded (a resumed run checks every file before it cuts any).
  void check_resumable(const RunState& s, const std::string& path) const {
    if (enabled_)
      SeriesWriter::check_resumable(path, columns_, s.profiles_bytes, s.profiles_rows,
                                    s.profiles_hash);
  }
  //! Continues `path` after the rows the checkpoint recorded (checked, then cut back).
  void restore(const RunState& s, const std::string& path) {
    if (enabled_)
      writer_ = std::make_unique<SeriesWriter>(path, columns_, s.profiles_bytes, s.profiles_rows,
                                               s.profiles_hash);
  }

private:
  bool enabled_;
  ProfileBins bins_;
  std::vector<std::string> columns_;
  std::unique_ptr<SeriesWriter> writer_;
};

} // namespace rolldem
