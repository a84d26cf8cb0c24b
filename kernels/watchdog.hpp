// Run-time watchdog of one Simulation: check() runs the scan (watchdog_scan.hpp) and judges it
// (watchdog_rules.hpp) against the previous good check; on a pass it keeps a copy of the state,
// so that a failure can save the last good state for inspection (failure_state()).
// Cost: one pass over the particles and their Verlet rows (no force evaluation) and three
// N x 3 copies, every kWatchdogEvery steps and on output steps.
#pragma once
#include "particle_snapshot.hpp"
#include "simulation.hpp"
#include "view_element.hpp"
#include "watchdog_rules.hpp"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

namespace rolldem {

template <class ExecSpace, class P = DoublePrecision>
class Watchdog {
public:
  using device_type = typename Simulation<ExecSpace, P>::device_type;

  Watchdog(const Simulation<ExecSpace, P>& sim, const WatchdogSettings& settings)
      : settings_(settings), wall_names_(sim.labels().walls) {
    rebase(sim.rayleigh_dt());
  }
  //! With the limits the simulation's config gave.
  explicit Watchdog(const Simulation<ExecSpace, P>& sim) : Watchdog(sim, sim.watchdog_settings()) {}

  // Starts a new energy baseline: the next check only records. Call when the physics changes
  // between two checks (a stage's contact table, moduli, dt or particles).
  void rebase(double rayleigh_time, const std::string& stage = "") {
    rayleigh_ = rayleigh_time;
    stage_ = stage;
    baseline_.reset();
  }

  // Checks the current state; on a pass (if `remember`) counts the check, makes it the energy
  // baseline and keeps it as the last good state.
  std::optional<WatchdogFailure> check(const Simulation<ExecSpace, P>& sim, bool remember = true) {
    last_ = scan(sim);
    WatchContext ctx;
    ctx.step = sim.steps();
    ctx.time = sim.time();
    ctx.dt = sim.dt();
    ctx.rayleigh_time = rayleigh_;
    ctx.stage = stage_;
    for (int w = 0; w < sim.walls().n; ++w)
      ctx.wall_speeds.push_back(norm(sim.walls().w[w].velocity));
    const WatchBaseline* before = baseline_ ? &*baseline_ : nullptr;
    const WatchVerdict verdict = judge(last_, before, ctx, settings_, sim.walls().n);
    if (!verdict.guard.empty()) {
      const WatchOffender who = offender(sim, verdict.particle);
      const WatchOffender other = verdict.guard == "overlap" && last_.overlap_j >= 0
                                      ? offender(sim, last_.overlap_j)
                                      : WatchOffender{};
      return describe(verdict, last_, before, ctx, settings_, who, other, wall_names_);
    }
    if (!remember)
      return std::nullopt;
    ++checks_;
    baseline_ = WatchBaseline{ctx.time, ctx.step, last_, ctx.wall_speeds};
    keep_good_state(sim);
    return std::nullopt;
  }

  const WatchScan& last_scan() const { return last_; }
  const WatchdogSettings& settings() const { return settings_; }
  long checks() const { return checks_; }
  bool has_good_state() const { return good_time_ >= 0; }
  long good_step() const { return good_step_; }
  double good_time() const { return good_time_; }

  //! The last state that passed a check.
  WatchdogGoodState failure_state() const {
    WatchdogGoodState g;
    g.time = good_time_;
    g.step = good_step_;
    g.particles = particles_in_id_order(good_);
    for (int k = 0; k < good_walls_.n; ++k)
      g.wall_points.push_back(good_walls_.w[k].point);
    return g;
  }

private:
  WatchScan scan(const Simulation<ExecSpace, P>& sim) const {
    const auto& p = sim.particles();
    WatchdogScanFunctor<ExecSpace, P> f{p,
                                        sim.neighbors().cur,
                                        sim.pair_params(),
                                        sim.contact_table().n_materials,
                                        sim.walls(),
                                        sim.gravity(),
                                        settings_.domain_lo,
                                        settings_.domain_hi,
                                        sim.periodic_box(),
                                        sim.contact_table().law == ContactLawKind::Hooke};
    WatchScan out;
    Kokkos::parallel_reduce("rolldem::watchdog", Kokkos::RangePolicy<ExecSpace>(0, p.n), f, out);
    return out;
  }

  WatchOffender offender(const Simulation<ExecSpace, P>& sim, int i) const {
    WatchOffender o;
    if (i < 0 || i >= sim.n())
      return o;
    const auto& p = sim.particles();
    o.index = i;
    o.id = view_element(p.id, i);
    o.name = sim.labels().particles.at(o.id);
    o.radius = view_element(p.radius, i);
    o.x = {view_element(p.x, i, 0), view_element(p.x, i, 1), view_element(p.x, i, 2)};
    o.v = {view_element(p.v, i, 0), view_element(p.v, i, 1), view_element(p.v, i, 2)};
    return o;
  }

  void keep_good_state(const Simulation<ExecSpace, P>& sim) {
    const auto& p = sim.particles();
    if (good_.n != p.n)
      good_.template allocate<field::snapshot>(p.n, "good_");
    for_each_particle_field<field::snapshot>(
        [](const char*, auto& to, const auto& from) { Kokkos::deep_copy(to, from); }, good_, p);
    good_walls_ = sim.walls();
    good_time_ = sim.time();
    good_step_ = sim.steps();
  }

  WatchdogSettings settings_;
  std::vector<std::string> wall_names_;
  double rayleigh_ = 0;
  std::string stage_;
  std::optional<WatchBaseline> baseline_;
  WatchScan last_;
  long checks_ = 0;
  ParticleViews<device_type, P> good_; //!< the field::snapshot fields only (the others empty)
  WallSet good_walls_;
  double good_time_ = -1;
  long good_step_ = -1;
};

} // namespace rolldem
