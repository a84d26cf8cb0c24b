// Seeded fuzzing of the checkpoint reader (app/run_checkpoint.hpp, kernels/checkpoint.hpp,
// Simulation::read_checkpoint), the way `rolldem run --resume` reads a checkpoint:
//   fuzz_checkpoint SCENE INPUTS SEED DIR
// (DIR is made if missing) runs SCENE's simulation for a few hundred steps (contacts, neighbour
// lists and wall histories in play), writes a real checkpoint of it to DIR/checkpoint.bin with
// write_run_checkpoint, then reads INPUTS damaged copies back with read_run_checkpoint. Each input
// is the checkpoint (every other four inputs its whole form, the one runs on several ranks write)
// with one random damage: a cut at any length, flipped bits, changed bytes, an
// overwritten, deleted, inserted or repeated range. Three in four are read as they are: every one
// must be refused with DamagedCheckpoint (its checksum), before the simulation's part is read and
// with the simulation unchanged -- never a resumed state. The fourth is "resealed": the damage is
// made inside the payload and the checksum recomputed, as a writer bug would leave it, so the
// parser behind the checksum sees it: it must refuse it with checkpoint::Error or read a state,
// never crash, hang (every input is timed) or throw anything else. Built in the main build (it
// needs Kokkos); the sanitizer build runs it under ASan and UBSan. Exit status 0, or 1 on the first
// failing input (its seed and damage printed, the input kept as DIR/failing.bin).
#include "app/run_checkpoint.hpp"
#include "kernels/checkpoint.hpp"
#include "kernels/kokkos_session.hpp"
#include "kernels/simulation.hpp"
#include "scene/checksum.hpp"
#include "scene/scene.hpp"
#include "setup/simulation_config.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>

namespace {

using namespace rolldem;
using Sim = Simulation<Kokkos::Serial>;
constexpr std::size_t kTrailer = 16; // "RDHASH64" and the hash (app/run_checkpoint.cpp)

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

// One random damage to bytes[lo, hi) (the whole file, or the payload only); says what it did.
std::string damage(std::string& bytes, std::size_t lo, std::size_t hi, std::mt19937_64& rng) {
  auto uniform = [&](std::size_t a, std::size_t b) { // in [a, b]
    return std::uniform_int_distribution<std::size_t>(a, b)(rng);
  };
  const std::string before = bytes;
  std::string what;
  switch (uniform(0, 6)) {
  case 0: { // a cut (a copy or a disk that ran out)
    const std::size_t n = uniform(lo, hi - 1);
    bytes.erase(n, hi - n);
    what = "cut at byte " + std::to_string(n);
    break;
  }
  case 1: { // flipped bits
    const std::size_t k = uniform(1, 8);
    for (std::size_t j = 0; j < k; ++j) {
      const std::size_t at = uniform(lo, hi - 1);
      bytes[at] = static_cast<char>(bytes[at] ^ (1 << uniform(0, 7)));
    }
    what = std::to_string(k) + " flipped bits";
    break;
  }
  case 2: { // changed bytes
    const std::size_t k = uniform(1, 16);
    for (std::size_t j = 0; j < k; ++j)
      bytes[uniform(lo, hi - 1)] = static_cast<char>(uniform(0, 255));
    what = std::to_string(k) + " changed bytes";
    break;
  }
  case 3: { // an overwritten range: zeros, 0xff or noise
    const std::size_t at = uniform(lo, hi - 1), n = std::min(uniform(1, 64), hi - at);
    const std::size_t fill = uniform(0, 2);
    for (std::size_t j = 0; j < n; ++j)
      bytes[at + j] = static_cast<char>(fill == 0 ? 0 : fill == 1 ? 0xff : uniform(0, 255));
    what = std::to_string(n) + " bytes overwritten at " + std::to_string(at);
    break;
  }
  case 4: { // inserted bytes
    const std::size_t at = uniform(lo, hi), n = uniform(1, 16);
    std::string extra(n, '\0');
    for (auto& c : extra)
      c = static_cast<char>(uniform(0, 255));
    bytes.insert(at, extra);
    what = std::to_string(n) + " bytes inserted at " + std::to_string(at);
    break;
  }
  case 5: { // a deleted range
    const std::size_t at = uniform(lo, hi - 1), n = std::min(uniform(1, 64), hi - at);
    bytes.erase(at, n);
    what = std::to_string(n) + " bytes deleted at " + std::to_string(at);
    break;
  }
  default: { // a range written twice (a block of a copy repeated)
    const std::size_t from = uniform(lo, hi - 1), n = std::min(uniform(1, 256), hi - from);
    const std::size_t to = uniform(lo, hi - n);
    bytes.replace(to, n, before.substr(from, n));
    what = std::to_string(n) + " bytes from " + std::to_string(from) + " repeated at " +
           std::to_string(to);
    break;
  }
  }
  if (bytes == before) { // a change that changed nothing: flip one bit instead
    const std::size_t at = uniform(lo, hi - 1);
    bytes[at] = static_cast<char>(bytes[at] ^ 1);
    what += ", then one flipped bit";
  }
  return what;
}

// A new checksum trailer for bytes (as if the writer had damaged its own payload).
void reseal(std::string& bytes) {
  const std::size_t payload = bytes.size() - kTrailer;
  const std::uint64_t sum = hash64(bytes.data(), payload);
  std::memcpy(bytes.data() + payload + 8, &sum, sizeof sum);
}

int fuzz(const std::string& scene_path, long inputs, unsigned long long seed,
         const std::string& dir) {
  std::filesystem::create_directories(dir);
  const scene::Scene scene = scene::parse_scene_file(scene_path);
  Sim sim(simulation_config(scene));
  for (int k = 0; k < 300; ++k)
    sim.step((k + 1) % 50 == 0);
  const std::string path = dir + "/checkpoint.bin";
  RunState state;
  state.vtk_times = {0, 0.01};
  state.extra_keys = {"pack_particles"};
  state.extra_values = {"151"};
  state.series_bytes = 1234;
  state.series_rows = 5;
  write_run_checkpoint(path, {scene.name, 42, false, "serial", 1, sim.time(), sim.steps()}, &state,
                       [&](std::ostream& out) { sim.write_checkpoint(out); });
  const std::string good = slurp(path);
  // The whole form too (what a run on several ranks writes): every other 4 inputs damage it.
  write_run_checkpoint(path, {scene.name, 42, false, "serial", 1, sim.time(), sim.steps()}, &state,
                       [&](std::ostream& out) { sim.write_whole_checkpoint(out); });
  const std::string good_whole = slurp(path);
  for (const std::string* form : {&good, &good_whole}) { // the undamaged checkpoints read back
    spit(path, *form);
    Sim back(simulation_config(scene));
    CheckpointHeader h;
    RunState s;
    read_run_checkpoint(path, h, s, [&](std::istream& in) { back.read_checkpoint(in); });
    if (back.steps() != sim.steps() || back.time() != sim.time()) {
      std::fprintf(stderr, "fuzz_checkpoint: the undamaged checkpoint does not read back\n");
      return 1;
    }
  }
  std::printf("fuzz_checkpoint: %s, %d particles after %ld steps: checkpoints of %zu bytes "
              "(whole form %zu)\n",
              scene.name.c_str(), sim.n(), sim.steps(), good.size(), good_whole.size());

  Sim target(simulation_config(scene)); // at t = 0: a resumed state would show
  const double t0 = target.time();
  const long steps0 = target.steps();
  std::mt19937_64 rng(seed);
  long refused = 0, resealed = 0, resealed_refused = 0;
  double slowest = 0;
  const auto start = std::chrono::steady_clock::now();
  for (long i = 0; i < inputs; ++i) {
    const std::string& base = (i / 4) % 2 ? good_whole : good;
    std::string bytes = base;
    const bool seal = i % 4 == 3;
    const std::string what = damage(bytes, 0, seal ? base.size() - kTrailer : base.size(), rng);
    if (seal)
      reseal(bytes);
    spit(path, bytes);
    bool read_simulation = false;
    std::string outcome = "read";
    const auto t = std::chrono::steady_clock::now();
    try {
      CheckpointHeader h;
      RunState s;
      read_run_checkpoint(path, h, s, [&](std::istream& in) {
        read_simulation = true;
        target.read_checkpoint(in);
      });
    } catch (const DamagedCheckpoint&) {
      outcome = "damaged";
    } catch (const checkpoint::Error&) {
      outcome = "refused";
    } catch (const std::exception& e) {
      outcome = std::string("another exception: ") + e.what();
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    slowest = std::max(slowest, seconds);
    std::string wrong;
    if (seconds > 10)
      wrong = "took " + std::to_string(seconds) + " s";
    if (!seal) {
      if (outcome != "damaged")
        wrong = "not refused as damaged (" + outcome + ")";
      else if (read_simulation)
        wrong = "the simulation's part was read before the checksum was checked";
      else if (target.time() != t0 || target.steps() != steps0)
        wrong = "the simulation changed";
      refused += outcome == "damaged";
    } else {
      ++resealed;
      if (outcome != "read" && outcome != "damaged" && outcome != "refused")
        wrong = outcome;
      resealed_refused += outcome != "read";
      if (outcome == "read")
        target = Sim(simulation_config(scene)); // back to t = 0 for the next inputs
    }
    if (!wrong.empty()) {
      spit(dir + "/failing.bin", bytes);
      std::fprintf(stderr, "fuzz_checkpoint: input %ld (seed %llu, %s%s): %s; kept as %s\n", i,
                   seed, what.c_str(), seal ? ", resealed" : "", wrong.c_str(),
                   (dir + "/failing.bin").c_str());
      return 1;
    }
  }
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("fuzz_checkpoint: %ld inputs (seed %llu) in %.2f s (slowest %.3f s): %ld of %ld "
              "damaged ones refused by the checksum; %ld resealed ones, %ld refused by the "
              "parser, %ld read, none crashed\n",
              inputs, seed, total, slowest, refused, inputs - resealed, resealed, resealed_refused,
              resealed - resealed_refused);
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: fuzz_checkpoint SCENE INPUTS SEED DIR\n");
    return 2;
  }
  KokkosSession kokkos(1);
  try {
    return fuzz(argv[1], std::atol(argv[2]), std::strtoull(argv[3], nullptr, 10), argv[4]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_checkpoint: %s\n", e.what());
    return 1;
  }
}
