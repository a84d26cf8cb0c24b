// The run-time watchdog's rules (host only, no Kokkos state): the domain a run may use, the
// limits, and the judgement of one scan against the previous one, with the message that names
// the step, time, particle, quantity and likely cause. The rules are documented in
// docs/scene-file.md ("Run-time watchdog"); the scan that feeds them is watchdog_scan.hpp.
#pragma once
#include "simulation_config.hpp"
#include "types.hpp"
#include "walls.hpp"
#include "watchdog_scan.hpp"

#include <optional>
#include <string>
#include <vector>

namespace rolldem {

// Steps between two checks when nothing else asks for one (output rows always do).
constexpr long kWatchdogEvery = 100;

// dt / Rayleigh time above which the watchdog's message blames the time step (2.5x the
// default 0.2), and the lowest measured onset of instability of a pack (EPSD, docs/results.md).
constexpr double kDtSuspectFraction = 0.5;
constexpr double kDtPackOnset = 1.5;

//! The last state that passed a check: particles in id order and the walls' points then.
//! The app saves it as a pack file (failure_state.csv).
struct WatchdogGoodState {
  double time = -1;
  long step = -1;
  std::vector<ParticleState> particles;
  std::vector<Vec3> wall_points;
};

// A particle the message names.
struct WatchOffender {
  int index = -1;   // current index in the simulation
  int id = -1;      // stable id (input order)
  std::string name; // scene name ("" if unnamed)
  Vec3 x{0, 0, 0}, v{0, 0, 0};
  real radius = 0;
};

// Everything about the run the judgement and the message need.
struct WatchContext {
  long step = 0;
  double time = 0;
  double dt = 0;
  double rayleigh_time = 0;        // at the current stage's moduli
  std::string stage;               // "" outside staged runs
  std::vector<double> wall_speeds; // |v| of each wall now
};

// One failed check.
struct WatchdogFailure {
  std::string guard;    // "non-finite", "overlap", "domain", "energy"
  std::string quantity; // e.g. "velocity vz", "overlap", "kinetic energy"
  double value = 0;
  long step = 0;
  double time = 0;
  WatchOffender particle;
  std::string message; // one paragraph: what, where, likely cause
};

// The previous good check, for the energy rule.
struct WatchBaseline {
  double time = 0;
  long step = 0;
  WatchScan scan;
  std::vector<double> wall_speeds;
};

// Index of the particle a failure of this scan is about (-1: the scan passes). Order: non-finite
// values, overlap, domain, then (with a baseline) energy.
struct WatchVerdict {
  std::string guard; // "" = passes
  int particle = -1;
};
WatchVerdict judge(const WatchScan& now, const WatchBaseline* before, const WatchContext& ctx,
                   const WatchdogSettings& settings, int n_walls);

// The message for a verdict; `other` is the second particle of an overlapping pair (or index -1).
WatchdogFailure describe(const WatchVerdict& verdict, const WatchScan& now,
                         const WatchBaseline* before, const WatchContext& ctx,
                         const WatchdogSettings& settings, const WatchOffender& who,
                         const WatchOffender& other, const std::vector<std::string>& wall_names);

// Allowed energy gain between two checks (J): see the energy rule in docs/scene-file.md.
double energy_allowance(const WatchScan& now, const WatchBaseline& before, double now_time,
                        const std::vector<double>& wall_speeds, int n_walls);

} // namespace rolldem
