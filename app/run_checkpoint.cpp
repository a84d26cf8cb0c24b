#include "run_checkpoint.hpp"

#include "atomic_file.hpp"
#include "kernels/checkpoint.hpp"
#include "scene/checksum.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <streambuf>
#include <unistd.h>
#include <vector>

namespace rolldem {
namespace {

constexpr const char* kMagic = "rolldem checkpoint";
// 2: watchdog counters; 3: VTK frames; 4: the checksum trailer, the state's time and step in the
// header, series.csv's hash; 5: profiles.csv's length, rows and hash.
constexpr std::uint32_t kVersion = 5;
constexpr std::uint32_t kByteOrder = 0x01020304; // reads back differently on another byte order
constexpr char kTrailerTag[8] = {'R', 'D', 'H', 'A', 'S', 'H', '6', '4'};
constexpr std::size_t kTrailerSize = sizeof kTrailerTag + sizeof(std::uint64_t);

// Passes every byte on to `out` and hashes it (unbuffered: the Writer writes whole fields).
class HashingBuf : public std::streambuf {
public:
  explicit HashingBuf(std::streambuf* out) : out_(out) {}
  const Hash64& hash() const { return hash_; }

protected:
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof()))
      return traits_type::not_eof(c);
    const char ch = traits_type::to_char_type(c);
    hash_.add(&ch, 1);
    return traits_type::eq_int_type(out_->sputc(ch), traits_type::eof()) ? traits_type::eof() : c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    hash_.add(s, static_cast<std::size_t>(n));
    return out_->sputn(s, n);
  }

private:
  std::streambuf* out_;
  Hash64 hash_;
};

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
  w("time", h.time);
  w("step", h.step);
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
  r("time", h.time);
  r("step", h.step);
  return h;
}

[[noreturn]] void damaged(const std::string& path, const std::string& why) {
  throw DamagedCheckpoint(path + " is damaged: " + why);
}

// The checksum of the file, before anything in it is believed. Returns the payload's length
// (the file without its trailer).
std::uint64_t check_sum(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw checkpoint::Error("cannot open " + path);
  in.seekg(0, std::ios::end);
  const auto end = in.tellg();
  if (end < 0)
    throw checkpoint::Error("cannot read " + path);
  const auto size = static_cast<std::uint64_t>(end);
  in.seekg(0);
  if (size < kTrailerSize)
    damaged(path, "it is only " + std::to_string(size) + " bytes long (truncated?)");
  const std::uint64_t payload = size - kTrailerSize;
  Hash64 hash;
  std::vector<char> buf(std::size_t(1) << 20);
  for (std::uint64_t left = payload; left > 0;) {
    const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(left, buf.size()));
    if (!in.read(buf.data(), static_cast<std::streamsize>(n)))
      throw checkpoint::Error("error reading " + path);
    hash.add(buf.data(), n);
    left -= n;
  }
  char tag[sizeof kTrailerTag];
  std::uint64_t stored = 0;
  if (!in.read(tag, sizeof tag) || !in.read(reinterpret_cast<char*>(&stored), sizeof stored))
    throw checkpoint::Error("error reading " + path);
  if (std::memcmp(tag, kTrailerTag, sizeof tag) != 0)
    damaged(path, "it does not end in its checksum (truncated, or not a whole checkpoint)");
  if (stored != hash.value())
    damaged(path, "its checksum does not match its contents (stored " + Hash64::to_hex(stored) +
                      ", computed " + Hash64::to_hex(hash.value()) +
                      "; a changed byte: bad disk or copy?)");
  return payload;
}

// A file whose checksum fails: an older format (no trailer) says so, anything else is damaged.
std::uint64_t verify(const std::string& path) {
  try {
    return check_sum(path);
  } catch (const DamagedCheckpoint&) {
    std::ifstream in(path, std::ios::binary);
    checkpoint::Reader r(in);
    std::string magic;
    std::uint32_t version = 0;
    try {
      magic = r.get_string();
      version = r.get<std::uint32_t>();
    } catch (const checkpoint::Error&) {
    }
    // Formats before 4 had no checksum: they end without its tag, and say their version.
    in.clear();
    char tag[sizeof kTrailerTag];
    const bool tagged = in.seekg(-static_cast<std::streamoff>(kTrailerSize), std::ios::end) &&
                        in.read(tag, sizeof tag) && std::memcmp(tag, kTrailerTag, sizeof tag) == 0;
    if (magic == kMagic && version >= 1 && version < kVersion && !tagged)
      throw checkpoint::Error(path + ": checkpoint format version " + std::to_string(version) +
                              ", this rolldem reads version " + std::to_string(kVersion));
    throw;
  }
}

// Keeps the checkpoint at `path` (if any) as its previous one: a hard link (or a copy where links
// are not supported) renamed over the old previous one, so neither name is ever missing or half
// written.
void keep_previous(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    return;
  const std::string prev = previous_checkpoint_path(path), tmp = prev + ".tmp";
  std::filesystem::remove(tmp, ec);
  if (::link(path.c_str(), tmp.c_str()) != 0) {
    std::filesystem::copy_file(path, tmp, std::filesystem::copy_options::overwrite_existing, ec);
    if (ec)
      throw std::runtime_error("cannot keep " + path + " as " + prev + ": " + ec.message());
  }
  if (std::rename(tmp.c_str(), prev.c_str()) != 0) {
    const std::string err = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + prev + ": " + err);
  }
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
  ar("series_hash", s.series_hash);
  ar("particle_steps", s.particle_steps);
  ar("wall_seconds", s.wall_seconds);
  ar("watchdog_checks", s.watchdog_checks);
  ar("stage_watchdog_checks", s.stage_watchdog_checks);
  ar("max_overlap", s.max_overlap);
  ar("stage_max_overlap", s.stage_max_overlap);
  ar("next_vtk", s.next_vtk);
  ar("vtk_times", s.vtk_times);
  ar("profiles_bytes", s.profiles_bytes);
  ar("profiles_rows", s.profiles_rows);
  ar("profiles_hash", s.profiles_hash);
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
                          const std::function<void(std::ostream&)>& simulation,
                          const std::function<void()>& before_rename) {
  write_file_atomic(
      path,
      [&](std::ostream& out) {
        HashingBuf buf(out.rdbuf());
        std::ostream hashed(&buf);
        checkpoint::Writer w(hashed);
        write_header(w, header);
        if (!header.finished) {
          RunState::fields(*state, w);
          simulation(hashed);
        }
        if (!hashed)
          throw checkpoint::Error("checkpoint: error writing " + path);
        const std::uint64_t sum = buf.hash().value();
        out.write(kTrailerTag, sizeof kTrailerTag);
        out.write(reinterpret_cast<const char*>(&sum), sizeof sum);
      },
      [&] {
        keep_previous(path);
        if (before_rename)
          before_rename();
      });
}

void verify_checkpoint(const std::string& path) {
  verify(path);
}

std::optional<CheckpointHeader> read_checkpoint_header(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    return std::nullopt;
  verify(path);
  std::ifstream in(path, std::ios::binary);
  checkpoint::Reader r(in);
  try {
    return read_header(r, path);
  } catch (const checkpoint::Error& e) {
    const std::string what = e.what();
    throw checkpoint::Error(what.rfind(path, 0) == 0 ? what : path + ": " + what);
  }
}

void read_run_checkpoint(const std::string& path, CheckpointHeader& header, RunState& state,
                         const std::function<void(std::istream&)>& simulation) {
  const std::uint64_t payload = verify(path);
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw checkpoint::Error("cannot open " + path);
  checkpoint::Reader r(in);
  try {
    header = read_header(r, path);
    if (!header.finished) {
      RunState::fields(state, r);
      simulation(in);
    }
    const auto at = in.tellg();
    if (!in || at < 0 || static_cast<std::uint64_t>(at) != payload)
      throw checkpoint::Error("its contents end at byte " + std::to_string(at) +
                              ", not at its checksum (byte " + std::to_string(payload) + ")");
  } catch (const checkpoint::Error& e) {
    const std::string what = e.what();
    if (what.rfind(path, 0) == 0)
      throw;
    throw checkpoint::Error(path + ": " + what);
  }
}

void remove_run_checkpoints(const std::string& path) {
  for (const std::string& p : {path, previous_checkpoint_path(path), path + ".tmp",
                               previous_checkpoint_path(path) + ".tmp", path + ".damaged"})
    std::filesystem::remove(p);
}

} // namespace rolldem
