#include "run_checkpoint.hpp"

#include "atomic_file.hpp"
#include "kernels/checkpoint.hpp"

#include <cstdio>
#include <fstream>
#include <iterator>

namespace rolldem {
namespace {

constexpr const char* kMagic = "rolldem checkpoint";
constexpr std::uint32_t kVersion = 3;            // 2: watchdog counters; 3: VTK frames
constexpr std::uint32_t kByteOrder = 0x01020304; // reads back differently on another byte order

struct Fnv1a {
  std::uint64_t h = 14695981039346656037ull;
  void add(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i)
      h = (h ^ p[i]) * 1099511628211ull;
  }
  void add(const std::string& s) {
    const std::uint64_t n = s.size();
    add(&n, sizeof n);
    add(s.data(), s.size());
  }
};

void add_particles(Fnv1a& f, const std::vector<scene::Particle>& particles) {
  for (const auto& p : particles) {
    f.add(p.name);
    f.add(p.material);
    f.add(&p.radius, sizeof p.radius);
    f.add(p.position.data(), sizeof p.position);
    f.add(p.velocity.data(), sizeof p.velocity);
    f.add(p.angular_velocity.data(), sizeof p.angular_velocity);
  }
}

void write_header(checkpoint::Writer& w, const CheckpointHeader& h) {
  w.put_string(kMagic);
  w.put(kVersion);
  w.put(kByteOrder);
  w("scene", h.scene_name);
  w("fingerprint", h.fingerprint);
  w("finished", h.finished);
  w("backend", h.backend);
  w("threads", h.threads);
}

CheckpointHeader read_header(checkpoint::Reader& r, const std::string& path) {
  std::string magic;
  try {
    magic = r.get_string();
  } catch (const checkpoint::Error&) {
  }
  if (magic != kMagic)
    throw checkpoint::Error(path + " is not a rolldem checkpoint");
  if (const auto v = r.get<std::uint32_t>(); v != kVersion)
    throw checkpoint::Error(path + ": checkpoint format version " + std::to_string(v) +
                            ", this rolldem reads version " + std::to_string(kVersion));
  if (r.get<std::uint32_t>() != kByteOrder)
    throw checkpoint::Error(path + ": checkpoint written on a machine of another byte order");
  CheckpointHeader h;
  r("scene", h.scene_name);
  r("fingerprint", h.fingerprint);
  r("finished", h.finished);
  r("backend", h.backend);
  r("threads", h.threads);
  return h;
}

} // namespace

template <class Self, class Archive>
void RunState::fields(Self& s, Archive& ar) {
  ar("stage", s.stage);
  ar("stage_t0", s.stage_t0);
  ar("wall_start", s.wall_start);
  ar("settle_energy", s.settle_energy);
  ar("next_output", s.next_output);
  ar("next_checkpoint", s.next_checkpoint);
  ar("next_frame", s.next_frame);
  ar("frame_index", s.frame_index);
  ar("moved_wall", s.moved_wall);
  ar("peak_pressure", s.peak_pressure);
  ar("summary_peak_pressure", s.summary_peak_pressure);
  ar("summary_peak_displacement", s.summary_peak_displacement);
  ar("extra_keys", s.extra_keys);
  ar("extra_values", s.extra_values);
  ar("pack_path", s.pack_path);
  ar("series_bytes", s.series_bytes);
  ar("series_rows", s.series_rows);
  ar("particle_steps", s.particle_steps);
  ar("wall_seconds", s.wall_seconds);
  ar("watchdog_checks", s.watchdog_checks);
  ar("stage_watchdog_checks", s.stage_watchdog_checks);
  ar("max_overlap", s.max_overlap);
  ar("stage_max_overlap", s.stage_max_overlap);
  ar("next_vtk", s.next_vtk);
  ar("vtk_times", s.vtk_times);
}

std::uint64_t scene_file_hash(const std::string& path, bool quick) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error("cannot read " + path);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Fnv1a f;
  f.add(bytes);
  f.add(quick ? "quick" : "full");
  return f.h;
}

std::uint64_t run_fingerprint(std::uint64_t file_hash, const scene::Scene& scene) {
  Fnv1a f;
  f.add(&file_hash, sizeof file_hash);
  f.add(scene.name);
  add_particles(f, scene.particles);
  return f.h;
}

// Raise when a code change changes the packs the same scene makes (the packing stages' physics,
// generation, dt rules): saved packs then no longer match and are made again.
constexpr std::uint32_t kPackingCode = 1;

std::string pack_fingerprint(const scene::Scene& scene) {
  Fnv1a f;
  f.add(&kPackingCode, sizeof kPackingCode);
  f.add(scene.packing_recipe);
  add_particles(f, scene.particles);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(f.h));
  return hex;
}

void write_run_checkpoint(const std::string& path, const CheckpointHeader& header,
                          const RunState* state,
                          const std::function<void(std::ostream&)>& simulation) {
  write_file_atomic(path, [&](std::ostream& out) {
    checkpoint::Writer w(out);
    write_header(w, header);
    if (header.finished)
      return;
    RunState::fields(*state, w);
    simulation(out);
  });
}

std::optional<CheckpointHeader> read_checkpoint_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return std::nullopt;
  checkpoint::Reader r(in);
  return read_header(r, path);
}

void read_run_checkpoint(const std::string& path, CheckpointHeader& header, RunState& state,
                         const std::function<void(std::istream&)>& simulation) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw checkpoint::Error("cannot open " + path);
  checkpoint::Reader r(in);
  try {
    header = read_header(r, path);
    if (header.finished)
      return;
    RunState::fields(state, r);
    simulation(in);
  } catch (const checkpoint::Error& e) {
    const std::string what = e.what();
    if (what.rfind(path, 0) == 0)
      throw;
    throw checkpoint::Error(path + ": " + what);
  }
}

} // namespace rolldem
