// The cases, their references and tolerances (docs/validation.md says why each tolerance).
#include "validation_suite.hpp"

#include "cases.hpp"
#include "hooke_collision.hpp"
#include "kernels/restitution.hpp"

#include <chrono>
#include <cmath>
#include <string>

namespace rolldem::validation {

namespace {

using scene::RollingModel;

const char* model_name(RollingModel m) {
  return m == RollingModel::Cdt ? "cdt" : m == RollingModel::Epsd ? "epsd" : "none";
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// Times one group of cases and prints a line about it.
class Group {
public:
  Group(std::FILE* progress, std::string name)
      : progress_(progress), name_(std::move(name)), t0_(std::chrono::steady_clock::now()) {}
  ~Group() {
    if (progress_)
      std::fprintf(progress_, "[validate] %-28s %6.1f s\n", name_.c_str(),
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count());
  }

private:
  std::FILE* progress_;
  std::string name_;
  std::chrono::steady_clock::time_point t0_;
};

} // namespace

template <class Space>
std::vector<Record> run_validation(const ValidationOptions& options) {
  const Numerics& num = options.numerics;
  std::vector<Record> out;
  auto add = [&](Record r) { out.push_back(std::move(r)); };

  // Paper Fig. 1: the rigid-body stop (validate/rolling_sphere.hpp). The contact's elasticity
  // shifts it by ~1e-5; the stop time is resolved to a step and a 1e-6 m/s threshold.
  const std::vector<double> psis = {5, 15, 25};
  for (RollingModel model : {RollingModel::Cdt, RollingModel::Epsd}) {
    Group g(options.progress, std::string("rolling sphere ") + model_name(model));
    const RollingRun run = rolling_stops<Space>(model, psis, num);
    for (size_t k = 0; k < psis.size(); ++k) {
      const fig1::Exact ex = fig1::exact(psis[k]);
      const std::string c =
          std::string("rolling sphere ") + model_name(model) + fmt(" psi=%g", psis[k]);
      add(make_record(c, "stop distance [m]", run.spheres[k].distance, ex.s, 1e-3));
      add(make_record(c, "stop time [s]", run.spheres[k].time, ex.t_stop, 5e-3));
    }
  }

  // Hertz head-on collisions, e = 0.75: two impact speeds, two size ratios.
  {
    Group g(options.progress, "hertz collision");
    const double e = 0.75, r1 = 1e-3;
    for (double ratio : {1.0, 2.0})
      for (double v0 : {0.2, 3.0}) {
        const double r2 = ratio * r1;
        const Measured m = pair_collision<Space>(e, r1, r2, v0, num);
        const double m1 = mass_of(r1), m2 = mass_of(r2);
        const double m_star = m1 * m2 / (m1 + m2), r_star = r1 * r2 / (r1 + r2);
        const double t_hertz = hertz_duration(damping_for_restitution(e), m_star, r_star, v0);
        const std::string c = fmt("hertz collision r2/r1=%g", ratio) + fmt(" v=%g", v0);
        add(make_record(c, "contact duration [s]", m.duration, t_hertz, 2e-2));
        add(make_record(c, "restitution", m.restitution, e, 5e-3));
      }
  }

  // Hooke (LAMMPS gran/hooke/history) collisions against the linear spring-dashpot's exact
  // solution (validate/hooke_collision.hpp): head on without limit_damping (t_c, exp(-gamma_n
  // t_c / 2)), with it (the force's zero), and oblique in the sticking limit (u -> -e u0).
  {
    Group g(options.progress, "hooke collision");
    const double tol = 2e-3; // second order at dt = t_c / 50; restitution: + its first-order bound
    for (double ratio : {1.0, 2.0}) {
      HookeCase c;
      c.r2 = ratio * c.r1;
      const double m_star = hooke_m_star(c);
      c.gamma_n = 0.3 * std::sqrt(c.kn / m_star); // e = 0.62
      const std::string name = fmt("hooke collision r2/r1=%g", ratio);
      for (bool limit : {false, true}) {
        c.limit_damping = limit;
        const HookeExact ex =
            limit ? hooke_limited(c.kn, c.gamma_n, m_star) : hooke_exact(c.kn, c.gamma_n, m_star);
        const HookeMeasured m = hooke_collision<Space>(c, num);
        const std::string n = limit ? name + " limit_damping" : name;
        add(make_record(n, "contact duration [s]", m.duration, ex.duration, tol));
        add(make_record(n, "restitution", m.restitution, ex.restitution,
                        tol + restitution_bound(c, m.dt, ex.restitution) / ex.restitution));
      }
      HookeCase o = c;
      o.limit_damping = false;
      o.gamma_t = 2.0 / 7.0 * o.gamma_n; // with kt = 2/7 kn: the tangential motion is the normal
      o.v_t = 0.1;
      o.mu = 0.5;
      const HookeMeasured mo = hooke_collision<Space>(o, num);
      // Against the measured normal restitution: the discrete tangential motion follows the
      // discrete normal one (the restitution's own error is the head-on record's).
      add(make_record(fmt("hooke oblique sticking r2/r1=%g", ratio),
                      "tangential rebound / -restitution", -mo.tangential_rebound / mo.restitution,
                      1, tol));
    }
  }

  // A sphere (psi = 10 deg) on slopes: rolls at g (sin t - tan psi cos t) / 1.4 on 13 deg, held
  // on 7 deg (the drift over 6e4 steps after 2e4 steps of settling, per radius).
  for (RollingModel model : {RollingModel::Cdt, RollingModel::Epsd}) {
    Group g(options.progress, std::string("slope ") + model_name(model));
    const double psi = 10, th = 13 * fig1::kDeg;
    const double a = fig1::kG * (std::sin(th) - std::tan(psi * fig1::kDeg) * std::cos(th)) / 1.4;
    const SlopeRun rolls = sphere_on_slope<Space>(model, psi, 13, 10000, 20000, num);
    add(make_record(std::string("slope 13 deg psi=10 ") + model_name(model), "acceleration [m/s^2]",
                    rolls.acceleration, a, 2e-3));
    const SlopeRun held = sphere_on_slope<Space>(model, psi, 7, 20000, 60000, num);
    add(make_record(std::string("slope 7 deg psi=10 ") + model_name(model), "drift / radius",
                    held.drift / fig1::kR, 0, 1e-9, 1));
  }

  // Elastic frictionless gas in a closed box: energy drift over 1e5 steps.
  {
    Group g(options.progress, "elastic gas");
    const EnergyRun run = elastic_gas<Space>(100000, num);
    add(make_record("elastic gas 64 spheres 1e5 steps", "max |E - E0| / E0", run.max_deviation, 0,
                    2e-3, 1));
  }

  // No creep: the Fig. 1 sphere at rest on a level floor (1e5 steps), per sqrt(g r) and r.
  for (RollingModel model : {RollingModel::Cdt, RollingModel::Epsd}) {
    Group g(options.progress, std::string("sphere at rest ") + model_name(model));
    const RestRun run = sphere_at_rest<Space>(model, 15, 100000, num);
    const std::string c = std::string("sphere at rest ") + model_name(model);
    add(make_record(c, "max speed / sqrt(g r)", run.max_speed / std::sqrt(fig1::kG * fig1::kR), 0,
                    1e-8, 1));
    add(make_record(c, "max drift / radius", run.max_drift / fig1::kR, 0, 1e-9, 1));
  }

  // A settled pack (200 spheres): no creep over 1e5 undamped steps, and the floor carries the
  // whole weight (side walls frictionless).
  for (RollingModel model : {RollingModel::Cdt, RollingModel::Epsd}) {
    Group g(options.progress, std::string("settled pack ") + model_name(model));
    const PackRun run = settled_pack<Space>(model, 0.15, 0.5, 100000, num);
    const double r_min = 0.75e-3;
    const std::string c = std::string("settled pack ") + model_name(model);
    add(make_record(c, "max speed / sqrt(g r_min)", run.rest.max_speed / std::sqrt(9.81 * r_min), 0,
                    1e-4, 1));
    add(make_record(c, "max drift / r_min", run.rest.max_drift / r_min, 0, 1e-4, 1));
    add(make_record(c, "floor load / weight", run.floor_load, 1, 1e-6));
  }
  return out;
}

template std::vector<Record> run_validation<Kokkos::Serial>(const ValidationOptions&);
#ifdef KOKKOS_ENABLE_OPENMP
template std::vector<Record> run_validation<Kokkos::OpenMP>(const ValidationOptions&);
#endif
#ifdef KOKKOS_ENABLE_CUDA
template std::vector<Record> run_validation<Kokkos::Cuda>(const ValidationOptions&);
#endif

} // namespace rolldem::validation
