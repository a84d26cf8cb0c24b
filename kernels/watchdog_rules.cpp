#include "watchdog_rules.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rolldem {
namespace {

std::string num(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}
std::string g4(double a) {
  return num("%.4g", a);
}
std::string vec(const Vec3& a) {
  return "(" + g4(a.x) + ", " + g4(a.y) + ", " + g4(a.z) + ")";
}

bool finite(double a) {
  return std::isfinite(a);
}

// By input order (the particle's id: the simulation renumbers particles as it sorts them) and
// its scene name if it has one.
std::string particle_label(const WatchOffender& p) {
  std::string s = "particle " + std::to_string(p.id);
  if (!p.name.empty())
    s += " \"" + p.name + "\"";
  return s;
}

std::string quantity_name(int q, int component) {
  static const char* names[] = {"position", "velocity", "angular velocity", "force", "torque"};
  static const char* prefix[] = {"", "v", "w", "f", "t"};
  return std::string(names[q]) + " " + prefix[q] + static_cast<char>('x' + component);
}

// The time step's share of the blame: "" when dt is well inside the stable range.
std::string dt_cause(const WatchContext& c) {
  if (!(c.rayleigh_time > 0) || c.dt <= kDtSuspectFraction * c.rayleigh_time)
    return "";
  return "dt = " + g4(c.dt) + " s is " + num("%.2g", c.dt / c.rayleigh_time) +
         "x the Rayleigh time " + g4(c.rayleigh_time) +
         " s of the smallest particle (at this stage's moduli), and packs go unstable from "
         "about " +
         num("%.2g", kDtPackOnset) +
         "x it (docs/results.md); use dt = \"auto\" "
         "(dt_fraction 0.2)";
}

std::string dt_ok(const WatchContext& c) {
  if (!(c.rayleigh_time > 0))
    return "";
  return " (dt = " + num("%.2g", c.dt / c.rayleigh_time) + "x the Rayleigh time, a stable step)";
}

} // namespace

double energy_allowance(const WatchScan& now, const WatchBaseline& before, double now_time,
                        const std::vector<double>& wall_speeds, int n_walls) {
  const double interval = now_time - before.time;
  double work = 0; // bound on the moving walls' work over the interval
  for (int w = 0; w < n_walls; ++w) {
    const double speed =
        std::max(w < static_cast<int>(wall_speeds.size()) ? wall_speeds[w] : 0.0,
                 w < static_cast<int>(before.wall_speeds.size()) ? before.wall_speeds[w] : 0.0);
    work += 4 * interval * speed * std::max(now.wall_force[w], before.scan.wall_force[w]);
  }
  const double rounding = 1e-9 * std::max(now.potential_scale, before.scan.potential_scale);
  return before.scan.kinetic + before.scan.elastic + work + rounding;
}

WatchVerdict judge(const WatchScan& now, const WatchBaseline* before, const WatchContext& ctx,
                   const WatchdogSettings& settings, int n_walls) {
  if (now.nonfinite >= 0)
    return {"non-finite", now.nonfinite};
  if (!finite(now.kinetic) || !finite(now.elastic) || !finite(now.potential))
    return {"non-finite", now.fastest >= 0 ? now.fastest : now.overlap_i};
  if (now.overlap > settings.max_overlap_fraction)
    return {"overlap", now.overlap_i};
  if (now.outside_i >= 0)
    return {"domain", now.outside_i};
  if (before) {
    const double gain = (now.kinetic + now.potential + now.elastic) -
                        (before->scan.kinetic + before->scan.potential + before->scan.elastic);
    if (gain > energy_allowance(now, *before, ctx.time, ctx.wall_speeds, n_walls))
      return {"energy", now.fastest};
  }
  return {};
}

WatchdogFailure describe(const WatchVerdict& verdict, const WatchScan& now,
                         const WatchBaseline* before, const WatchContext& ctx,
                         const WatchdogSettings& settings, const WatchOffender& who,
                         const WatchOffender& other, const std::vector<std::string>& wall_names) {
  WatchdogFailure f;
  f.guard = verdict.guard;
  f.step = ctx.step;
  f.time = ctx.time;
  f.particle = who;
  std::string what, hint;
  if (verdict.guard == "non-finite") {
    if (now.nonfinite >= 0) {
      f.quantity = quantity_name(now.nonfinite_quantity, now.nonfinite_component);
      f.value = now.nonfinite_value;
      what = f.quantity + " = " + g4(f.value) + " is not a finite number";
    } else {
      f.quantity = "kinetic energy";
      f.value = now.kinetic;
      what = "the kinetic energy overflows (" + g4(now.kinetic) + " J; this particle's speed is " +
             g4(now.max_speed) + " m/s)";
    }
    hint = "a value grew without bound";
    if (dt_cause(ctx).empty())
      hint += dt_ok(ctx) + ": look for particles placed deep inside each other or a wall, or an "
                           "extreme velocity or stiffness in the scene";
  } else if (verdict.guard == "overlap") {
    f.quantity = "overlap";
    f.value = now.overlap;
    const std::string with = now.overlap_j >= 0
                                 ? particle_label(other)
                                 : "wall " + std::to_string(-1 - now.overlap_j) + " \"" +
                                       wall_names.at(-1 - now.overlap_j) + "\"";
    what =
        "overlaps " + with + " by " + g4(now.overlap_depth) + " m = " + num("%.3g", now.overlap) +
        " of the smaller radius, more than simulation.max_overlap_fraction = " +
        g4(settings.max_overlap_fraction) + " (approach speed " + g4(now.overlap_speed) + " m/s)";
    hint = "the contact is too soft for its approach speed (the Hertz overlap grows as v^(4/5) "
           "E^(-2/5))" +
           dt_ok(ctx) +
           ": raise youngs_modulus (or the stage's modulus_scale), lower the speeds, or raise "
           "simulation.max_overlap_fraction if deep overlaps are intended (soft packing)";
  } else if (verdict.guard == "domain") {
    f.quantity = "position";
    f.value = now.outside;
    what = "is at " + vec(who.x) + " m, " + g4(now.outside) + " m outside the domain " +
           vec(settings.domain_lo) + " .. " + vec(settings.domain_hi) + " m (velocity " +
           vec(who.v) + " m/s)";
    hint = "it left through an open side or passed through a wall: check that the walls' normals "
           "point into the material and the initial velocities; set simulation.domain_min and "
           "domain_max if the run needs more room";
  } else {
    f.quantity = "kinetic energy";
    f.value = now.kinetic;
    const double e_now = now.kinetic + now.potential + now.elastic;
    const double e_before = before->scan.kinetic + before->scan.potential + before->scan.elastic;
    what = "is the fastest particle (" + g4(now.max_speed) +
           " m/s) as the kinetic energy went from " + g4(before->scan.kinetic) + " J to " +
           g4(now.kinetic) + " J since step " + std::to_string(before->step) +
           ": kinetic + gravitational + elastic energy grew by " + g4(e_now - e_before) +
           " J, more than the " +
           g4(energy_allowance(now, *before, ctx.time, ctx.wall_speeds,
                               static_cast<int>(ctx.wall_speeds.size()))) +
           " J that the energy in motion and in the contacts at that check and the moving walls "
           "can supply";
    hint = "the integration is unstable for these contacts";
    if (dt_cause(ctx).empty())
      hint += dt_ok(ctx) + ": lower dt (or dt_fraction) and report it";
  }
  const std::string dt = dt_cause(ctx);
  if (!dt.empty())
    hint = dt;
  f.message = "watchdog stopped the run at step " + std::to_string(ctx.step) +
              ", t = " + num("%.6g", ctx.time) + " s" +
              (ctx.stage.empty() ? "" : " (stage \"" + ctx.stage + "\")") + ": " +
              particle_label(who) + " " + what + ". Likely cause: " + hint + ".";
  return f;
}

} // namespace rolldem
