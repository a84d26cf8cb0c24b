// The run driver's side of checkpoints: series.csv continued after a checkpoint's row (and
// refused when its recorded part changed), the checkpoint file's header and state round trip,
// its checksum (every flipped bit found), the previous checkpoint kept beside it, a SIGKILL
// between the temporary file and the rename, refusals of foreign or truncated files, the .pvd
// files a resumed run rewrites, the scene fingerprints, and atomic writes that leave the old
// file when writing fails.
#include "app/atomic_file.hpp"
#include "app/run_checkpoint.hpp"
#include "app/series_writer.hpp"
#include "app/vtk_collection.hpp"
#include "kernels/checkpoint.hpp"
#include "scene/checksum.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <utility>
#include <vector>

namespace {

using namespace rolldem;
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << s;
}

class RunCheckpoint : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rolldem_test_run_checkpoint_" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

} // namespace

TEST_F(RunCheckpoint, SeriesContinuesAfterTheCheckpointsRow) {
  const std::string path = (dir_ / "series.csv").string();
  std::uint64_t bytes = 0, hash = 0;
  long rows = 0;
  {
    SeriesWriter w(path, {"t", "a"});
    w.write_row({0.0, 1.0});
    w.write_row({0.5, 2.0});
    bytes = w.bytes();
    rows = w.rows();
    hash = w.hash();
    w.write_row({1.0, 3.0}); // after the checkpoint: to be cut
  }
  EXPECT_EQ(hash, hash64(std::string("t,a\n0,1\n0.5,2\n")));
  EXPECT_EQ(rows, 2);
  EXPECT_EQ(bytes, std::string("t,a\n0,1\n0.5,2\n").size());
  spit(path, slurp(path) + "1.5,4"); // a row cut off in mid-write
  {
    SeriesWriter w(path, {"t", "a"}, bytes, rows, hash);
    w.write_row({1.0, 3.5});
    EXPECT_EQ(w.rows(), 3);
    EXPECT_EQ(w.bytes(), fs::file_size(path));
    EXPECT_EQ(w.hash(), hash64(slurp(path))); // the next checkpoint's record
  }
  EXPECT_EQ(slurp(path), "t,a\n0,1\n0.5,2\n1,3.5\n");

  // A file shorter than recorded, or with other columns, is not continued.
  EXPECT_THROW(SeriesWriter(path, {"t", "a"}, 1000, 3, hash), checkpoint::Error);
  EXPECT_THROW(SeriesWriter(path, {"t", "b"}, bytes, rows, hash), checkpoint::Error);
  EXPECT_THROW(SeriesWriter((dir_ / "missing.csv").string(), {"t", "a"}, bytes, rows, hash),
               checkpoint::Error);
  EXPECT_EQ(slurp(path), "t,a\n0,1\n0.5,2\n1,3.5\n"); // refusals change nothing
}

// The recorded rows of a series.csv are checked before the file is continued: a changed digit
// (same shape) by the checksum, a broken row with its line and column; the file stays as it was.
TEST_F(RunCheckpoint, DamagedSeriesIsRefusedUnchanged) {
  const std::string path = (dir_ / "series.csv").string();
  std::uint64_t bytes = 0, hash = 0;
  long rows = 0;
  {
    SeriesWriter w(path, {"t", "a", "b"});
    for (int k = 0; k < 5; ++k)
      w.write_row({0.25 * k, 1.5 * k, -2.0});
    bytes = w.bytes();
    rows = w.rows();
    hash = w.hash();
  }
  const std::string good = slurp(path); // "t,a,b\n0,0,-2\n0.25,1.5,-2\n0.5,3,-2\n..."
  auto refused = [&](const std::string& text) {
    spit(path, text);
    try {
      SeriesWriter w(path, {"t", "a", "b"}, bytes, rows, hash);
    } catch (const checkpoint::Error& e) {
      EXPECT_EQ(slurp(path), text) << "a refusal changed the file";
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  std::string changed = good;
  changed[changed.find("1.5")] = '7'; // another number, the same shape
  const std::string sum = refused(changed);
  EXPECT_EQ(sum.rfind(path + " is damaged: its first " + std::to_string(bytes) + " bytes", 0), 0u)
      << sum;
  std::string letter = good;
  letter[letter.find("0.5,3")] = 'x'; // line 4, column 1
  EXPECT_EQ(refused(letter).rfind(path + ":4:1: damaged: \"x.5\" is not a number", 0), 0u)
      << refused(letter);
  std::string columns = good;
  columns.replace(columns.find("0.25,1.5,-2"), 11, "0.25,1.5-2,");
  EXPECT_EQ(refused(columns).rfind(path + ":3:", 0), 0u) << refused(columns);
  EXPECT_EQ(refused(good.substr(0, good.size() - 3)).rfind(path + " is damaged: it has ", 0), 0u);
  // Rows after the recorded ones are the resumed run's to cut.
  EXPECT_EQ(refused(good + "1.25,3,4\n"), "accepted");
  EXPECT_EQ(slurp(path), good);
}

TEST_F(RunCheckpoint, HeaderAndStateRoundTrip) {
  const std::string path = (dir_ / "checkpoint.bin").string();
  EXPECT_FALSE(read_checkpoint_header(path).has_value());

  CheckpointHeader h{"box/psi30", 0x1234567890abcdefull, false, "openmp", 2, 0.1375, 5500};
  RunState s;
  s.stage = 2;
  s.stage_t0 = 0.125;
  s.wall_start = {0.04, 0, 0};
  s.settle_energy = 1e-9;
  s.next_output = 0.13;
  s.next_checkpoint = 0.14;
  s.next_frame = 0.135;
  s.frame_index = 27;
  s.next_vtk = 0.125;
  s.vtk_times = {0, 0.05, 0.1};
  s.moved_wall = 2;
  s.peak_pressure = 160.5;
  s.summary_peak_pressure = 160.5;
  s.summary_peak_displacement = 1.35e-3;
  s.extra_keys = {"inertial_number", "pack_particles"};
  s.extra_values = {"1.0e-03", "2400"};
  s.pack_path = "out/pack.csv";
  s.series_bytes = 12345;
  s.series_rows = 66;
  s.series_hash = 0xfeedfacecafef00dull;
  s.particle_steps = 987654321;
  s.wall_seconds = 42.5;
  s.watchdog_checks = 812;
  s.stage_watchdog_checks = 40;
  s.max_overlap = 0.0125;
  s.stage_max_overlap = 0.0075;
  write_run_checkpoint(path, h, &s, [](std::ostream& out) { out << "SIMULATION"; });
  EXPECT_FALSE(fs::exists(path + ".tmp"));

  const auto only = read_checkpoint_header(path);
  ASSERT_TRUE(only.has_value());
  EXPECT_EQ(only->scene_name, "box/psi30");
  EXPECT_EQ(only->fingerprint, h.fingerprint);
  EXPECT_FALSE(only->finished);
  EXPECT_EQ(only->backend, "openmp");
  EXPECT_EQ(only->threads, 2);
  EXPECT_EQ(only->time, 0.1375);
  EXPECT_EQ(only->step, 5500);

  CheckpointHeader h2;
  RunState r;
  std::string rest;
  read_run_checkpoint(path, h2, r, [&](std::istream& in) {
    rest.resize(10);
    in.read(rest.data(), 10);
  });
  EXPECT_EQ(rest, "SIMULATION"); // the simulation's part follows the driver's state exactly,
  EXPECT_THROW(read_run_checkpoint(path, h2, r,
                                   [&](std::istream& in) {
                                     rest.assign(std::istreambuf_iterator<char>(in),
                                                 std::istreambuf_iterator<char>());
                                   }),
               checkpoint::Error); // and the checksum trailer follows it
  EXPECT_EQ(r.stage, 2);
  EXPECT_EQ(r.stage_t0, 0.125);
  EXPECT_EQ(r.wall_start.x, 0.04);
  EXPECT_EQ(r.settle_energy, 1e-9);
  EXPECT_EQ(r.next_output, 0.13);
  EXPECT_EQ(r.next_checkpoint, 0.14);
  EXPECT_EQ(r.next_frame, 0.135);
  EXPECT_EQ(r.frame_index, 27);
  EXPECT_EQ(r.next_vtk, 0.125);
  EXPECT_EQ(r.vtk_times, (std::vector<double>{0, 0.05, 0.1}));
  EXPECT_EQ(r.moved_wall, 2);
  EXPECT_EQ(r.peak_pressure, 160.5);
  EXPECT_EQ(r.summary_peak_displacement, 1.35e-3);
  EXPECT_EQ(r.extra_keys, s.extra_keys);
  EXPECT_EQ(r.extra_values, s.extra_values);
  EXPECT_EQ(r.pack_path, "out/pack.csv");
  EXPECT_EQ(r.series_bytes, 12345u);
  EXPECT_EQ(r.series_rows, 66);
  EXPECT_EQ(r.series_hash, s.series_hash);
  EXPECT_EQ(r.particle_steps, 987654321);
  EXPECT_EQ(r.wall_seconds, 42.5);
  EXPECT_EQ(r.watchdog_checks, 812);
  EXPECT_EQ(r.stage_watchdog_checks, 40);
  EXPECT_EQ(r.max_overlap, 0.0125);
  EXPECT_EQ(r.stage_max_overlap, 0.0075);

  // Finished: the header alone, and the simulation's part is not read.
  h.finished = true;
  write_run_checkpoint(path, h, nullptr, {});
  bool read_simulation = false;
  read_run_checkpoint(path, h2, r, [&](std::istream&) { read_simulation = true; });
  EXPECT_TRUE(h2.finished);
  EXPECT_FALSE(read_simulation);
}

TEST_F(RunCheckpoint, ForeignAndTruncatedFilesAreRefused) {
  const std::string path = (dir_ / "checkpoint.bin").string();
  spit(path, "t,a\n0,1\n");
  EXPECT_THROW(read_checkpoint_header(path), checkpoint::Error);
  spit(path, "");
  EXPECT_THROW(read_checkpoint_header(path), checkpoint::Error);

  RunState s;
  write_run_checkpoint(path, {"x", 1, false, "serial", 1}, &s,
                       [](std::ostream& out) { out << "SIM"; });
  const std::string full = slurp(path);
  for (std::size_t cut : {std::size_t(0), std::size_t(7), full.size() / 2, full.size() - 20,
                          full.size() - 16, full.size() - 1}) {
    spit(path, full.substr(0, cut));
    CheckpointHeader h;
    RunState r;
    try {
      read_run_checkpoint(path, h, r, [](std::istream&) {});
      ADD_FAILURE() << "a truncated checkpoint was read (cut at " << cut << ")";
    } catch (const DamagedCheckpoint& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path + " is damaged: ", 0), 0u)
          << "the message names the file and says it is damaged: " << e.what();
    }
    EXPECT_THROW(read_checkpoint_header(path), DamagedCheckpoint) << cut;
  }
  // A simulation that reads less (or more) than was written is an error too.
  spit(path, full);
  CheckpointHeader h;
  RunState r;
  EXPECT_THROW(read_run_checkpoint(path, h, r, [](std::istream& in) { in.get(); }),
               checkpoint::Error);
  read_run_checkpoint(path, h, r, [](std::istream& in) {
    char sim[3];
    in.read(sim, 3);
  });
  // A checkpoint of format version 3 (no checksum) says so.
  std::ostringstream old;
  checkpoint::Writer w(old);
  w.put_string("rolldem checkpoint");
  w.put(std::uint32_t(3));
  spit(path, old.str() + "and the rest of an old checkpoint");
  try {
    read_checkpoint_header(path);
    ADD_FAILURE() << "read";
  } catch (const checkpoint::Error& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint format version 3, this rolldem reads "
                                         "version 5"),
              std::string::npos)
        << e.what();
  }
}

TEST(Checksum, EveryFlippedBitAndEveryCutChangesTheHash) {
  std::mt19937_64 rng(26);
  std::string bytes(203, '\0'); // not a whole number of words
  for (auto& c : bytes)
    c = static_cast<char>(rng());
  const std::uint64_t h = hash64(bytes);
  for (std::size_t i = 0; i < bytes.size(); ++i)
    for (int b = 0; b < 8; ++b) {
      std::string flipped = bytes;
      flipped[i] = static_cast<char>(flipped[i] ^ (1 << b));
      ASSERT_NE(hash64(flipped), h) << "byte " << i << " bit " << b;
    }
  for (std::size_t n = 0; n < bytes.size(); ++n)
    ASSERT_NE(hash64(bytes.substr(0, n)), h) << n;
  EXPECT_NE(hash64(bytes + '\0'), h); // zero padding is not the same as zero bytes
  EXPECT_NE(hash64(std::string(8, '\0')), hash64(std::string(7, '\0')));
  // Fed in any pieces, the same hash.
  for (std::size_t piece : {1, 3, 7, 8, 13, 64}) {
    Hash64 inc;
    for (std::size_t at = 0; at < bytes.size(); at += piece)
      inc.add(bytes.substr(at, piece));
    EXPECT_EQ(inc.value(), h) << piece;
    EXPECT_EQ(inc.length(), bytes.size());
  }
  // The definition of docs/scene-file.md, spelled out for one word and a tail.
  const std::string nine = "ABCDEFGHI";
  std::uint64_t w0 = 0;
  for (int b = 7; b >= 0; --b)
    w0 = (w0 << 8) | static_cast<unsigned char>(nine[b]);
  const std::uint64_t expected = Hash64::mix(
      Hash64::mix(Hash64::mix(0x9e3779b97f4a7c15ull ^ w0) ^ std::uint64_t('I')) ^ Hash64::mix(9));
  EXPECT_EQ(hash64(nine), expected);
  EXPECT_EQ(Hash64::to_hex(0x00ab), "00000000000000ab");
}

// A bit of every byte of a checkpoint file, header, state, simulation part and trailer (every bit
// of the trailer), flipped one at a time: each is refused as damaged before the simulation's part
// is read. (Every bit of a buffer, in memory: Checksum.EveryFlippedBitAndEveryCutChangesTheHash.)
TEST_F(RunCheckpoint, EveryFlippedBitOfACheckpointIsRefused) {
  const std::string path = (dir_ / "checkpoint.bin").string();
  RunState s;
  s.vtk_times = {0, 0.5};
  s.extra_keys = {"k"};
  s.extra_values = {"v"};
  std::string sim(300, '\0');
  std::mt19937_64 rng(7);
  for (auto& c : sim)
    c = static_cast<char>(rng());
  write_run_checkpoint(path, {"scene", 42, false, "serial", 1, 0.5, 100}, &s,
                       [&](std::ostream& out) { out << sim; });
  const std::string good = slurp(path);
  int refused = 0;
  int flips = 0;
  for (std::size_t i = 0; i < good.size(); ++i)
    for (int b = 0; b < 8; ++b) {
      if (i + 16 < good.size() && b != static_cast<int>((3 * i) % 8))
        continue; // one bit of each byte but the trailer's, a different one byte to byte
      ++flips;
      std::string bad = good;
      bad[i] = static_cast<char>(bad[i] ^ (1 << b));
      spit(path, bad);
      CheckpointHeader h;
      RunState r;
      bool read_simulation = false;
      try {
        read_run_checkpoint(path, h, r, [&](std::istream&) { read_simulation = true; });
      } catch (const DamagedCheckpoint&) {
        ++refused;
      }
      ASSERT_FALSE(read_simulation) << "byte " << i << " bit " << b;
    }
  EXPECT_EQ(refused, flips);
  EXPECT_EQ(flips, static_cast<int>(good.size() - 16 + 8 * 16));
}

// checkpoint.bin.prev is the checkpoint before the current one; a new run's clean-up removes both.
TEST_F(RunCheckpoint, PreviousCheckpointIsKeptAndReadable) {
  const std::string path = (dir_ / "checkpoint.bin").string();
  const std::string prev = previous_checkpoint_path(path);
  EXPECT_EQ(prev, path + ".prev");
  RunState s;
  auto write = [&](double t, const std::string& sim) {
    write_run_checkpoint(path, {"scene", 42, false, "serial", 1, t, long(t * 100)}, &s,
                         [&](std::ostream& out) { out << sim; });
  };
  auto sim_of = [](const std::string& p) {
    CheckpointHeader h;
    RunState r;
    std::string rest;
    read_run_checkpoint(p, h, r, [&](std::istream& in) {
      char c[5];
      in.read(c, 5);
      rest.assign(c, 5);
    });
    return rest;
  };
  write(0.1, "AAAAA");
  EXPECT_FALSE(fs::exists(prev)); // nothing before the first
  write(0.2, "BBBBB");
  EXPECT_EQ(sim_of(path), "BBBBB");
  EXPECT_EQ(sim_of(prev), "AAAAA");
  write(0.3, "CCCCC");
  EXPECT_EQ(sim_of(path), "CCCCC");
  EXPECT_EQ(sim_of(prev), "BBBBB");
  EXPECT_EQ(read_checkpoint_header(prev)->time, 0.2);
  // The current one damaged: it is refused, the previous one still reads.
  std::string bad = slurp(path);
  bad[bad.size() / 2] ^= 0x10;
  spit(path, bad);
  EXPECT_THROW(read_checkpoint_header(path), DamagedCheckpoint);
  EXPECT_EQ(sim_of(prev), "BBBBB");
  // The finished marker keeps the last state as the previous one.
  write(0.4, "DDDDD");
  write_run_checkpoint(path, {"scene", 42, true, "serial", 1, 0.5, 50}, nullptr, {});
  EXPECT_TRUE(read_checkpoint_header(path)->finished);
  EXPECT_EQ(sim_of(prev), "DDDDD");
  remove_run_checkpoints(path);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(prev));
}

// A process killed by SIGKILL after the new checkpoint's temporary file is complete and the
// previous one kept, just before the rename: checkpoint.bin is still the last complete one, the
// next write succeeds over the left-over temporary file.
TEST_F(RunCheckpoint, SigkillBeforeTheRenameLeavesAnIntactCheckpoint) {
  const std::string path = (dir_ / "checkpoint.bin").string();
  RunState s;
  auto write = [&](double t, const std::string& sim, const std::function<void()>& hook) {
    write_run_checkpoint(
        path, {"scene", 42, false, "serial", 1, t, long(t * 100)}, &s,
        [&](std::ostream& out) { out << sim; }, hook);
  };
  auto sim_of = [](const std::string& p) {
    CheckpointHeader h;
    RunState r;
    std::string rest;
    read_run_checkpoint(p, h, r, [&](std::istream& in) {
      char c[3];
      in.read(c, 3);
      rest.assign(c, 3);
    });
    return std::make_pair(h.time, rest);
  };
  write(0.1, "one", {});
  write(0.2, "two", {});
  std::fflush(nullptr);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    write(0.3, "new", [] { ::raise(SIGKILL); });
    ::_exit(0); // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << status;
  EXPECT_TRUE(fs::exists(path + ".tmp")) << "killed after the temporary file was written";
  EXPECT_EQ(sim_of(path), std::make_pair(0.2, std::string("two")));
  EXPECT_EQ(sim_of(path + ".prev").second, "two"); // kept just before the kill: the same state
  write(0.3, "new", {});
  EXPECT_EQ(sim_of(path), std::make_pair(0.3, std::string("new")));
  EXPECT_EQ(sim_of(path + ".prev").second, "two");
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

// The .pvd files a resumed run rewrites: as the checkpoint recorded them (later frames allowed),
// every frame they will list complete; a refusal names line and column.
TEST_F(RunCheckpoint, CollectionsAreCheckedBeforeTheyAreRewritten) {
  const fs::path pvd = dir_ / "particles.pvd";
  fs::create_directories(dir_ / "vtk");
  const std::string vtp = "<VTKFile>...</VTKFile>\n";
  std::vector<vtk::CollectionEntry> all;
  for (int k = 0; k < 4; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "vtk/particles_%05d.vtp", k);
    all.push_back({0.125 * k, name});
    spit(dir_ / name, vtp);
  }
  const std::vector<vtk::CollectionEntry> recorded(all.begin(), all.begin() + 3);
  vtk::check_collection(pvd.string(), {}); // no file, no frame: a run stopped before its first
  EXPECT_THROW(vtk::check_collection(pvd.string(), recorded), checkpoint::Error); // missing
  vtk::write_collection(pvd.string(), all);
  vtk::check_collection(pvd.string(), recorded); // a frame after the checkpoint
  vtk::check_collection(pvd.string(), all);
  auto message = [&](const std::string& text, const std::vector<vtk::CollectionEntry>& e) {
    spit(pvd, text);
    try {
      vtk::check_collection(pvd.string(), e);
    } catch (const checkpoint::Error& err) {
      EXPECT_EQ(slurp(pvd), text);
      return std::string(err.what());
    }
    return std::string("accepted");
  };
  const std::string good = vtk::collection_xml(all);
  std::string time = good;
  time.replace(time.find("0.25"), 4, "0.26"); // frame 2's time, line 6
  const std::string t = message(time, recorded);
  EXPECT_EQ(t.rfind(pvd.string() + ":6:", 0), 0u) << t;
  EXPECT_NE(t.find("frame 2 of the checkpoint"), std::string::npos) << t;
  EXPECT_EQ(message(good.substr(0, good.size() - 12), recorded).rfind(pvd.string() + ":", 0), 0u);
  EXPECT_EQ(message(vtk::collection_xml(recorded), all).rfind(pvd.string() + ":7:", 0), 0u);
  spit(pvd, good);
  spit(dir_ / "vtk/particles_00001.vtp", vtp.substr(0, 10)); // a frame cut short
  try {
    vtk::check_collection(pvd.string(), recorded);
    ADD_FAILURE() << "accepted";
  } catch (const checkpoint::Error& e) {
    EXPECT_NE(std::string(e.what()).find("particles_00001.vtp is damaged"), std::string::npos)
        << e.what();
  }
  fs::remove(dir_ / "vtk/particles_00001.vtp");
  EXPECT_THROW(vtk::check_collection(pvd.string(), recorded), checkpoint::Error);
}

TEST_F(RunCheckpoint, FingerprintsSeeEveryChange) {
  const fs::path scene = dir_ / "s.toml";
  spit(scene, "[simulation]\nduration = 1.0\n");
  const auto h = scene_file_hash(scene.string(), false);
  EXPECT_EQ(h, scene_file_hash(scene.string(), false));
  EXPECT_NE(h, scene_file_hash(scene.string(), true)); // --quick
  spit(scene, "[simulation]\nduration = 1.5\n");
  EXPECT_NE(h, scene_file_hash(scene.string(), false));

  scene::Scene s;
  s.name = "box/psi0";
  scene::Particle p;
  p.radius = 1e-3;
  p.material = "glass";
  s.particles = {p, p};
  const auto f = run_fingerprint(h, s);
  EXPECT_NE(f, run_fingerprint(h + 1, s));
  scene::Scene other = s;
  other.name = "box/psi30";
  EXPECT_NE(f, run_fingerprint(h, other));
  other = s;
  other.particles[1].position[2] = 1e-9; // a variant's pack changed
  EXPECT_NE(f, run_fingerprint(h, other));
}

TEST_F(RunCheckpoint, FailedAtomicWriteKeepsTheOldFile) {
  const std::string path = (dir_ / "summary.json").string();
  write_file_atomic(path, std::string("old\n"));
  EXPECT_THROW(write_file_atomic(path,
                                 [](std::ostream& out) {
                                   out << "half of the new";
                                   throw std::runtime_error("disk full");
                                 }),
               std::runtime_error);
  EXPECT_EQ(slurp(path), "old\n");
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  write_file_atomic(path, std::string("new\n"));
  EXPECT_EQ(slurp(path), "new\n");
}
