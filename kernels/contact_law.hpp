// The contact law of one contact: Hertz normal force with restitution-calibrated damping,
// Mindlin-type tangential history spring capped by Coulomb friction, and rolling resistance
// (none / CDT = paper eq. (5) / EPSD = Ai et al. 2011 model C). Compile-time switches remove
// the code a scene does not need; the same function serves particle pairs and walls.
#pragma once
#include "contact_table.hpp"
#include "types.hpp"

namespace rolldem {

// Rolling policy chosen once on the host: kRollingNone/Cdt/Epsd, or Mixed (per-pair switch).
enum RollingPolicy : int { kPolicyNone = 0, kPolicyCdt = 1, kPolicyEpsd = 2, kPolicyMixed = 3 };

// Geometry and kinematics of one contact seen from body i.
struct ContactKinematics {
  Vec3 n;             // unit normal from i's centre toward the other body
  real delta;         // overlap, > 0
  real lever;         // distance from i's centre to the contact point (its radius)
  real r_eff;         // R* = r_i r_j / (r_i + r_j) (wall: r_i); also the rolling radius r_ij
  real m_eff;         // m* (wall: m_i)
  real inertia_eff;   // 1 / (1/I_i + 1/I_j) (wall: I_i): CDT step limiter
  real inertia_roll;  // EPSD: 1/(1/(I_i+m_i r_i^2) + 1/(I_j+m_j r_j^2)) (wall: I_i + m_i r_i^2)
  Vec3 dv;            // v_i - v_j at t + dt/2 (velocity Verlet's half step)
  Vec3 w_lever;       // r_i w_i + r_j w_j (wall: r_i w_i): contact-point velocity from spin
  Vec3 dv_pred;       // the same two predicted at t + dt, where the force is evaluated: used
  Vec3 w_lever_pred;  // by the dashpots only (Damping), so they are second order in dt
  Vec3 w_rel;         // w_i - w_j (wall: w_i)
};

struct ContactResult {
  Vec3 force;       // on i
  Vec3 n_cross_ft;  // n x (tangential force on i): torque on i = lever n x f_t
  Vec3 rolling;     // rolling resistance moment on i (on j: its opposite)
  real fn;          // magnitude of the normal force (>= 0)
  // Total torque on i about its centre.
  KOKKOS_FORCEINLINE_FUNCTION Vec3 torque(real lever) const { return lever * n_cross_ft + rolling; }
};

// Removes the normal component of a stored tangential vector and restores its length, so
// history follows the contact plane as the pair rotates.
// Between two steps the normal turns by ~|w| dt, so q = (h.n)^2/|h|^2 is tiny and the length
// factor 1/sqrt(1 - q) is taken from its series (error < q^3 < 1e-12 for q < 1e-4).
KOKKOS_FORCEINLINE_FUNCTION Vec3 rotate_into_plane(Vec3 h, Vec3 n) {
  const real m0 = dot(h, h);
  if (m0 == 0) return h;
  const real hn = dot(h, n);
  h = h - hn * n;
  const real q = hn * hn / m0;
  if (q < real(1e-4)) return (1 + q * (real(0.5) + real(0.375) * q)) * h;
  const real m1 = dot(h, h);
  return m1 > 0 ? math::sqrt(m0 / m1) * h : Vec3{0, 0, 0};
}

// CDT, paper eq. (5): M = -w_rel/|w_rel| mu_r r_ij |F_n|. Regularised so it never reverses
// w_rel within one step: its magnitude is capped by the torque that would just stop the
// relative rotation in this step, I_eff |w_rel| / dt. Hence M . w_rel <= 0 always (it can
// only dissipate), M -> 0 smoothly as w_rel -> 0, and a particle at rest gets no torque.
// Written as M = -k w_rel with k = min(m_plastic / |w_rel|, I_eff / dt): the square root is
// needed only on the plastic branch.
KOKKOS_FORCEINLINE_FUNCTION Vec3 cdt_moment(const PairParams& p, const ContactKinematics& c, real fn,
                                       real dt) {
  const real w2 = dot(c.w_rel, c.w_rel);
  const real m_plastic = p.mu_r * c.r_eff * fn;
  const real k_stop = c.inertia_eff / dt;
  const real k = k_stop * k_stop * w2 <= m_plastic * m_plastic ? k_stop : m_plastic / math::sqrt(w2);
  return (-k) * c.w_rel;
}

// EPSD (Ai et al. 2011, model C; stiffness of Iwashita & Oda form k_r = 2.25 S_n mu_r^2 r_ij^2):
// an incremental rolling spring on the rolling part of w_rel (twist excluded), capped at
// mu_r r_ij |F_n|, plus a dashpot eta_r * 2 sqrt(I_r k_r) that is off while the spring is at
// its limit (f = 0 in Ai et al.).
// The total (spring + dashpot) is also capped at mu_r r_ij |F_n|: an uncapped dashpot on the soft
// spring of a small psi reaches several times the plastic limit while the spring loads, which
// eq. (5) does not allow (it made the rolling sphere stop 0.1 % short at psi = 5 deg).
// dt_hist: the time the spring advances by (0 when forces are re-evaluated without a step).
KOKKOS_FORCEINLINE_FUNCTION Vec3 epsd_moment(const PairParams& p, const ContactKinematics& c, real fn,
                                        real s_n, real dt_hist, Vec3& spring) {
  const Vec3 w_roll = c.w_rel - dot(c.w_rel, c.n) * c.n;
  const real k_r = real(2.25) * s_n * p.mu_r * p.mu_r * c.r_eff * c.r_eff;
  spring = rotate_into_plane(spring, c.n);
  spring += (-k_r * dt_hist) * w_roll;
  const real m_plastic = p.mu_r * c.r_eff * fn;
  const real m = norm(spring);
  if (m > m_plastic) {
    spring = (m_plastic / m) * spring;
    return spring;
  }
  const real c_r = p.rolling_damping * 2 * math::sqrt(c.inertia_roll * k_r);
  const Vec3 total = spring + (-c_r) * w_roll;
  const real t2 = dot(total, total);
  return t2 > m_plastic * m_plastic ? (m_plastic / math::sqrt(t2)) * total : total;
}

// shear: tangential spring displacement of this contact (history, updated in place);
// spring: EPSD rolling spring moment (history, updated in place; unused otherwise).
// dt: the time step (CDT limiter); dt_hist: the time the histories advance by, dt in a step
// and 0 when the forces of the current state are re-evaluated (set-up, stage changes).
template <bool Friction, bool Damping, int Rolling>
KOKKOS_FORCEINLINE_FUNCTION ContactResult contact_force(const PairParams& p, const ContactKinematics& c,
                                                   real dt, real dt_hist, Vec3& shear,
                                                   Vec3& spring) {
  ContactResult out;
  const real sqrt_rd = math::sqrt(c.r_eff * c.delta);
  const real s_n = 2 * p.e_star * sqrt_rd;  // normal tangent stiffness dF_n/d(delta)
  real fn = real(2.0 / 3.0) * s_n * c.delta;  // 4/3 E* sqrt(R*) delta^{3/2}
  real damp_n = 0;  // sqrt(m* S_n)
  if constexpr (Damping) {
    damp_n = math::sqrt(c.m_eff * s_n);
    fn += p.gamma_n * damp_n * dot(c.dv_pred, c.n);
  }
  fn = math::max(fn, real(0));  // no attraction
  out.fn = fn;
  out.force = (-fn) * c.n;
  out.n_cross_ft = {0, 0, 0};
  out.rolling = {0, 0, 0};

  if constexpr (Friction) {
    const Vec3 v_c = c.dv + cross(c.w_lever, c.n);
    const Vec3 v_t = v_c - dot(v_c, c.n) * c.n;
    shear = rotate_into_plane(shear, c.n);
    shear += dt_hist * v_t;
    const real s_t = 8 * p.g_star * sqrt_rd;
    Vec3 f_damp{0, 0, 0};
    // sqrt(m* S_t) = sqrt(m* S_n) sqrt(4 G*/E*): the second factor is a pair constant.
    if constexpr (Damping) {
      const Vec3 u_c = c.dv_pred + cross(c.w_lever_pred, c.n);
      const Vec3 u_t = u_c - dot(u_c, c.n) * c.n;
      f_damp = (-p.gamma_n * damp_n * p.sqrt_st_over_sn) * u_t;
    }
    Vec3 f_t = (-s_t) * shear + f_damp;
    const real f_max = p.mu * fn;
    const real f_mag2 = dot(f_t, f_t);
    if (f_mag2 > f_max * f_max) {
      // Sliding: cap at Coulomb and reset the spring so it holds the capped force.
      f_t = (f_max / math::sqrt(f_mag2)) * f_t;
      shear = (real(-1) / s_t) * (f_t - f_damp);
    }
    out.force += f_t;
    out.n_cross_ft = cross(c.n, f_t);
  } else {
    (void)shear;
  }

  if constexpr (Rolling == kPolicyCdt) {
    out.rolling = cdt_moment(p, c, fn, dt);
  } else if constexpr (Rolling == kPolicyEpsd) {
    out.rolling = epsd_moment(p, c, fn, s_n, dt_hist, spring);
  } else if constexpr (Rolling == kPolicyMixed) {
    if (p.rolling == kRollingCdt) out.rolling = cdt_moment(p, c, fn, dt);
    else if (p.rolling == kRollingEpsd) out.rolling = epsd_moment(p, c, fn, s_n, dt_hist, spring);
  } else {
    (void)spring;
  }
  return out;
}

// A step's evaluation: the histories advance by dt.
template <bool Friction, bool Damping, int Rolling>
KOKKOS_FORCEINLINE_FUNCTION ContactResult contact_force(const PairParams& p, const ContactKinematics& c,
                                                   real dt, Vec3& shear, Vec3& spring) {
  return contact_force<Friction, Damping, Rolling>(p, c, dt, dt, shear, spring);
}

}  // namespace rolldem
