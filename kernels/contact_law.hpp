// The contact law of one contact: Hertz normal force with restitution-calibrated damping and a
// Mindlin-type tangential history spring (HertzLaw), or LAMMPS's linear spring-dashpot with
// history (HookeLaw), either capped by Coulomb friction, and rolling resistance
// (none / CDT = paper eq. (5) / EPSD = Ai et al. 2011 model C). Compile-time switches remove
// the code a scene does not need; the same function serves particle pairs and walls.
#pragma once
#include "pair_params.hpp"
#include "types.hpp"

namespace rolldem {

// Geometry and kinematics of one contact seen from body i, in the law's scalar T.
template <class T>
struct ContactKinematicsT {
  using Vec3 = Vec3T<T>;
  Vec3 n;            // unit normal from i's centre toward the other body
  T delta;           // overlap, > 0
  T lever;           // distance from i's centre to the contact point (its radius)
  T r_eff;           // R* = r_i r_j / (r_i + r_j) (wall: r_i); also the rolling radius r_ij
  T m_eff;           // m* (wall: m_i)
  T inertia_eff;     // 1 / (1/I_i + 1/I_j) (wall: I_i): CDT dashpot (relative spin)
  T inertia_roll;    // EPSD: 1/(1/(I_i+m_i r_i^2) + 1/(I_j+m_j r_j^2)) (wall: I_i + m_i r_i^2)
                     // = 3.5 inertia_eff for solid spheres (I = 2/5 m r^2)
  Vec3 dv;           // v_i - v_j at t + dt/2 (velocity Verlet's half step)
  Vec3 w_lever;      // r_i w_i + r_j w_j (wall: r_i w_i): contact-point velocity from spin
  Vec3 dv_pred;      // the same two predicted at t + dt, where the force is evaluated: used
  Vec3 w_lever_pred; // by the dashpots only (Damping), so they are second order in dt
  Vec3 w_rel;        // w_i - w_j (wall: w_i)
};

template <class T>
struct ContactResultT {
  using Vec3 = Vec3T<T>;
  Vec3 force;      // on i
  Vec3 n_cross_ft; // n x (tangential force on i): torque on i = lever n x f_t
  Vec3 rolling;    // rolling resistance moment on i (on j: its opposite)
  T fn;            // the normal force (>= 0; Hooke without limit_damping: < 0 when it pulls)
  // Total torque on i about its centre.
  KOKKOS_FORCEINLINE_FUNCTION Vec3 torque(T lever) const { return lever * n_cross_ft + rolling; }
};
using ContactKinematics = ContactKinematicsT<real>;
using ContactResult = ContactResultT<real>;

// Removes the normal component of a stored tangential vector and restores its length, so
// history follows the contact plane as the pair rotates. Branch-free (a zero vector, or one
// along n, comes back zero).
template <class T>
KOKKOS_FORCEINLINE_FUNCTION Vec3T<T> rotate_into_plane(Vec3T<T> h, Vec3T<T> n) {
  const T m0 = dot(h, h);
  h = h - dot(h, n) * n;
  const T m1 = dot(h, h);
  return (m1 > 0 ? math::sqrt(m0 / m1) : T(0)) * h;
}

// The plastic limit both rolling springs share: a spring beyond mu_r r_ij |F_n| is cut back to it
// and is then the moment (perfectly plastic, dashpot off); below it the moment is spring +
// dashpot, that total capped at the limit too. One square root: only one of the two is capped.
template <class T>
KOKKOS_FORCEINLINE_FUNCTION Vec3T<T> capped_rolling_moment(Vec3T<T>& spring, Vec3T<T> dashpot,
                                                           T m_plastic) {
  using Vec3 = Vec3T<T>;
  const T limit2 = m_plastic * m_plastic;
  const T h2 = dot(spring, spring);
  const bool plastic = h2 > limit2;
  const Vec3 m = select(plastic, spring, spring + dashpot);
  const T m2 = plastic ? h2 : dot(m, m);
  const Vec3 capped = (m2 > limit2 ? m_plastic / math::sqrt(m2) : T(1)) * m;
  spring = select(plastic, capped, spring);
  return capped;
}

// CDT's stick spring: k_r = I_eff / (kCdtStepsPerRadian dt)^2 (see cdt_moment).
constexpr real kCdtStepsPerRadian = 5;
constexpr real kCdtStepsPerRadian2 = kCdtStepsPerRadian * kCdtStepsPerRadian;

//! What the contact law needs of the step, computed once per launch on the host (no division
//! by dt per contact).
//! Computed in double and rounded once to the law's scalar T.
template <class T>
struct StepConstantsT {
  T dt_hist;     //!< the time the histories advance by: dt in a step, 0 to re-evaluate
  T cdt_k_per_i; //!< CDT k_r / I_eff = 1 / (kCdtStepsPerRadian stick_dt)^2
  T cdt_c_per_i; //!< CDT dashpot / (eta_r I_eff) = 2 / (kCdtStepsPerRadian stick_dt)
  KOKKOS_INLINE_FUNCTION static StepConstantsT of(real stick_dt, real dt_hist) {
    return {static_cast<T>(dt_hist),
            static_cast<T>(1 / (kCdtStepsPerRadian2 * stick_dt * stick_dt)),
            static_cast<T>((2 / kCdtStepsPerRadian) / stick_dt)};
  }
};
using StepConstants = StepConstantsT<real>;

//! CDT, paper eq. (5): M = -w_rel/|w_rel| mu_r r_ij |F_n| while the pair rolls, any sub-limit
//! moment held without turning once it stops. An elastic-plastic spring on the whole w_rel:
//! spring += -k_r dt_hist w_rel, k_r = I_eff / (5 dt)^2 (dt = Simulation::stick_dt), plus a
//! dashpot 2 eta_r sqrt(I_eff k_r) below the cap mu_r r_ij |F_n|; kept in the lab frame.
//! Derivation, stability bound (14 contacts at eta_r = 0.3) and history: docs/design.md.
template <class T>
KOKKOS_FORCEINLINE_FUNCTION Vec3T<T> cdt_moment(const PairParamsT<T>& p,
                                                const ContactKinematicsT<T>& c, T fn,
                                                const StepConstantsT<T>& k, Vec3T<T>& spring) {
  spring += (-k.cdt_k_per_i * c.inertia_eff * k.dt_hist) * c.w_rel;
  const T c_r = p.rolling_damping * k.cdt_c_per_i * c.inertia_eff; // 2 eta sqrt(I k_r)
  return capped_rolling_moment(spring, (-c_r) * c.w_rel, p.mu_r * c.r_eff * fn);
}

//! EPSD (Ai et al. 2011, model C): an incremental spring on the rolling part of w_rel (twist
//! excluded), k_r = 2.25 S_n mu_r^2 r_ij^2 (Iwashita & Oda), plus a dashpot
//! eta_r 2 sqrt(I_r k_r), the total capped at mu_r r_ij |F_n| (docs/design.md: why the total).
template <class T>
KOKKOS_FORCEINLINE_FUNCTION Vec3T<T> epsd_moment(const PairParamsT<T>& p,
                                                 const ContactKinematicsT<T>& c, T fn, T s_n,
                                                 const StepConstantsT<T>& k, Vec3T<T>& spring) {
  const Vec3T<T> w_roll = c.w_rel - dot(c.w_rel, c.n) * c.n;
  const T k_r = T(2.25) * s_n * p.mu_r * p.mu_r * c.r_eff * c.r_eff;
  spring = rotate_into_plane(spring, c.n);
  spring += (-k_r * k.dt_hist) * w_roll;
  const T c_r = p.rolling_damping * 2 * math::sqrt(c.inertia_roll * k_r);
  return capped_rolling_moment(spring, (-c_r) * w_roll, p.mu_r * c.r_eff * fn);
}

// What a law's normal part gives the shared tangential and rolling parts of one contact.
template <class T>
struct NormalPartT {
  T fn;  // the normal force on the pair, along -n on i (Hooke without limit_damping: may be < 0)
  T cap; // |fn|: what the Coulomb and rolling limits scale with
  T s_n; // the normal stiffness dF_n/d(delta): EPSD's rolling stiffness scales with it
  T k_t; // tangential spring stiffness (Friction)
  T c_t; // tangential dashpot coefficient, f = -c_t u_t (Friction and Damping)
};

//! Hertz: F = 4/3 E* sqrt(R*) delta^{3/2} + gamma_n sqrt(m* S_n) delta-dot, S_n = 2 E* sqrt(R*
//! delta), F >= 0; tangential S_t = 8 G* sqrt(R* delta), dashpot gamma_n sqrt(m* S_t).
struct HertzLaw {
  static constexpr ContactLawKind kind = ContactLawKind::Hertz;
  template <bool Damping, class T>
  KOKKOS_FORCEINLINE_FUNCTION static NormalPartT<T> normal(const PairParamsT<T>& p,
                                                           const ContactKinematicsT<T>& c) {
    NormalPartT<T> out;
    const T sqrt_rd = math::sqrt(c.r_eff * c.delta);
    out.s_n = 2 * p.e_star * sqrt_rd;        // normal tangent stiffness dF_n/d(delta)
    T fn = T(2.0 / 3.0) * out.s_n * c.delta; // 4/3 E* sqrt(R*) delta^{3/2}
    out.c_t = 0;
    if constexpr (Damping) {
      const T damp_n = math::sqrt(c.m_eff * out.s_n); // sqrt(m* S_n)
      fn += p.gamma_n * damp_n * dot(c.dv_pred, c.n);
      // sqrt(m* S_t) = sqrt(m* S_n) sqrt(4 G*/E*): the second factor is a pair constant.
      out.c_t = p.gamma_n * damp_n * p.sqrt_st_over_sn;
    }
    fn = math::max(fn, T(0)); // no attraction
    out.fn = fn;
    out.cap = fn;
    out.k_t = 8 * p.g_star * sqrt_rd;
    return out;
  }
};

//! Hooke (LAMMPS gran/hooke/history): F = kn delta + m* gamma_n delta-dot, floored at 0 with
//! limit_damping (per pair, a select); tangential spring kt, dashpot m* gamma_t. gamma_n and
//! gamma_t are per unit effective mass [1/s], as LAMMPS's.
struct HookeLaw {
  static constexpr ContactLawKind kind = ContactLawKind::Hooke;
  template <bool Damping, class T>
  KOKKOS_FORCEINLINE_FUNCTION static NormalPartT<T> normal(const PairParamsT<T>& p,
                                                           const ContactKinematicsT<T>& c) {
    NormalPartT<T> out;
    T fn = p.kn() * c.delta;
    out.c_t = 0;
    if constexpr (Damping) {
      fn += c.m_eff * p.hooke_gamma_n() * dot(c.dv_pred, c.n);
      out.c_t = c.m_eff * p.hooke_gamma_t();
    }
    fn = p.limit_damping ? math::max(fn, T(0)) : fn;
    out.fn = fn;
    out.cap = fn < 0 ? -fn : fn;
    out.s_n = p.kn();
    out.k_t = p.kt();
    return out;
  }
};

// The law itself, branch-free (selects only), so that a loop over contacts vectorises.
// Law: HertzLaw or HookeLaw (its normal part; tangential and rolling parts are shared).
// shear: tangential spring displacement of this contact (history, updated in place);
// spring: the rolling spring moment of CDT or EPSD (history, updated in place; unused otherwise).
// The overlap must be >= 0 (a pair kernel passes 0 for pairs apart and discards the result).
template <bool Friction, bool Damping, RollingModels Rolling, class Law = HertzLaw, class T>
KOKKOS_FORCEINLINE_FUNCTION ContactResultT<T>
contact_force(const PairParamsT<T>& p, const ContactKinematicsT<T>& c, const StepConstantsT<T>& k,
              Vec3T<T>& shear, Vec3T<T>& spring) {
  using Vec3 = Vec3T<T>;
  ContactResultT<T> out;
  const NormalPartT<T> nrm = Law::template normal<Damping>(p, c);
  const T fn = nrm.cap;
  out.fn = nrm.fn;
  out.force = (-nrm.fn) * c.n;
  out.n_cross_ft = {0, 0, 0};
  out.rolling = {0, 0, 0};

  if constexpr (Friction) {
    const T s_t = nrm.k_t;
    const Vec3 v_c = c.dv + cross(c.w_lever, c.n);
    const Vec3 v_t = v_c - dot(v_c, c.n) * c.n;
    shear = rotate_into_plane(shear, c.n);
    shear += k.dt_hist * v_t;
    Vec3 f_damp{0, 0, 0};
    if constexpr (Damping) {
      const Vec3 u_c = c.dv_pred + cross(c.w_lever_pred, c.n);
      const Vec3 u_t = u_c - dot(u_c, c.n) * c.n;
      f_damp = (-nrm.c_t) * u_t;
    }
    const Vec3 f_spring = (-s_t) * shear + f_damp;
    const T f_max = p.mu * fn;
    const T f_mag2 = dot(f_spring, f_spring);
    // Sliding: cap at Coulomb and reset the spring so it holds the capped force (LAMMPS's
    // rescaling: shear = (f_max/|f|) (shear + c_t u_t / k_t) - c_t u_t / k_t).
    const bool slide = f_mag2 > f_max * f_max;
    const Vec3 f_t = (slide ? f_max / math::sqrt(f_mag2) : T(1)) * f_spring;
    shear = select(slide, (T(-1) / s_t) * (f_t - f_damp), shear);
    out.force += f_t;
    out.n_cross_ft = cross(c.n, f_t);
  } else {
    (void)shear;
  }

  if constexpr (Rolling == kCdtBit) {
    out.rolling = cdt_moment(p, c, fn, k, spring);
  } else if constexpr (Rolling == kEpsdBit) {
    out.rolling = epsd_moment(p, c, fn, nrm.s_n, k, spring);
  } else if constexpr (Rolling == kCdtAndEpsd) { // both: the pair's model decides
    Vec3 s_cdt = spring, s_epsd = spring;
    const Vec3 m_cdt = cdt_moment(p, c, fn, k, s_cdt);
    const Vec3 m_epsd = epsd_moment(p, c, fn, nrm.s_n, k, s_epsd);
    const bool cdt = p.rolling == RollingModel::Cdt, epsd = p.rolling == RollingModel::Epsd;
    out.rolling = select(cdt, m_cdt, select(epsd, m_epsd, Vec3{0, 0, 0}));
    spring = select(cdt, s_cdt, select(epsd, s_epsd, spring));
  } else {
    (void)spring;
  }
  return out;
}

// dt: the step CDT's stick spring is sized for (Simulation::stick_dt); dt_hist: the time the
// histories advance by, dt in a step and 0 when the forces of the current state are re-evaluated
// (set-up, stage changes).
template <bool Friction, bool Damping, RollingModels Rolling, class Law = HertzLaw, class T>
KOKKOS_FORCEINLINE_FUNCTION ContactResultT<T>
contact_force(const PairParamsT<T>& p, const ContactKinematicsT<T>& c, real dt, real dt_hist,
              Vec3T<T>& shear, Vec3T<T>& spring) {
  return contact_force<Friction, Damping, Rolling, Law>(p, c, StepConstantsT<T>::of(dt, dt_hist),
                                                        shear, spring);
}

// A step's evaluation: the histories advance by dt.
template <bool Friction, bool Damping, RollingModels Rolling, class Law = HertzLaw, class T>
KOKKOS_FORCEINLINE_FUNCTION ContactResultT<T> contact_force(const PairParamsT<T>& p,
                                                            const ContactKinematicsT<T>& c, real dt,
                                                            Vec3T<T>& shear, Vec3T<T>& spring) {
  return contact_force<Friction, Damping, Rolling, Law>(p, c, dt, dt, shear, spring);
}

} // namespace rolldem
