// The run driver's side of checkpoints: series.csv continued after a checkpoint's row, the
// checkpoint file's header and state round trip, refusals of foreign or truncated files, the
// scene fingerprints, and atomic writes that leave the old file when writing fails.
#include "app/atomic_file.hpp"
#include "app/run_checkpoint.hpp"
#include "app/series_writer.hpp"
#include "kernels/checkpoint.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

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
  std::uint64_t bytes = 0;
  long rows = 0;
  {
    SeriesWriter w(path, {"t", "a"});
    w.write_row({0.0, 1.0});
    w.write_row({0.5, 2.0});
    bytes = w.bytes();
    rows = w.rows();
    w.write_row({1.0, 3.0}); // after the checkpoint: to be cut
  }
  EXPECT_EQ(rows, 2);
  EXPECT_EQ(bytes, std::string("t,a\n0,1\n0.5,2\n").size());
  spit(path, slurp(path) + "1.5,4"); // a row cut off in mid-write
  {
    SeriesWriter w(path, {"t", "a"}, bytes, rows);
    w.write_row({1.0, 3.5});
    EXPECT_EQ(w.rows(), 3);
    EXPECT_EQ(w.bytes(), fs::file_size(path));
  }
  EXPECT_EQ(slurp(path), "t,a\n0,1\n0.5,2\n1,3.5\n");

  // A file shorter than recorded, or with other columns, is not continued.
  EXPECT_THROW(SeriesWriter(path, {"t", "a"}, 1000, 3), std::runtime_error);
  EXPECT_THROW(SeriesWriter(path, {"t", "b"}, bytes, rows), std::runtime_error);
  EXPECT_THROW(SeriesWriter((dir_ / "missing.csv").string(), {"t", "a"}, bytes, rows),
               std::runtime_error);
  EXPECT_EQ(slurp(path), "t,a\n0,1\n0.5,2\n1,3.5\n"); // refusals change nothing
}

TEST_F(RunCheckpoint, HeaderAndStateRoundTrip) {
  const std::string path = (dir_ / "checkpoint.bin").string();
  EXPECT_FALSE(read_checkpoint_header(path).has_value());

  CheckpointHeader h{"box/psi30", 0x1234567890abcdefull, false, "openmp", 2};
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

  CheckpointHeader h2;
  RunState r;
  std::string rest;
  read_run_checkpoint(path, h2, r, [&](std::istream& in) {
    rest.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  });
  EXPECT_EQ(rest, "SIMULATION"); // the simulation's part follows the driver's state exactly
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
  spit(path, full.substr(0, full.size() - 20)); // cut inside the run state
  CheckpointHeader h;
  RunState r;
  try {
    read_run_checkpoint(path, h, r, [](std::istream&) {});
    ADD_FAILURE() << "a truncated checkpoint was read";
  } catch (const checkpoint::Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path, 0), 0u)
        << "the message names the file: " << e.what();
  }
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
