// Viscous damping of the Hertz contact calibrated to a coefficient of restitution.
#pragma once

namespace rolldem {

// Damping law (Tsuji et al. 1992 form, as in EDEM/LIGGGHTS):
//   F_n = 4/3 E* sqrt(R*) d^{3/2} + gamma_n sqrt(m* S_n) d',   S_n = 2 E* sqrt(R* d),
// clamped at F_n >= 0 (no attraction). Because the damping scales as d^{1/4}, the
// restitution depends on gamma_n only, not on impact speed, sizes or moduli. The usual
// closed form gamma_n = -2 sqrt(5/6) ln e / sqrt(ln^2 e + pi^2) is only approximate for
// Hertz (it is exact for a linear spring); we instead solve the dimensionless collision
//   x'' = -x^{3/2} - gamma_n sqrt(3/2) x^{1/4} x',  x(0) = 0, x'(0) = 1
// with RK4 and invert e(gamma_n) by bisection, so a collision returns exactly e.
double damping_for_restitution(double restitution);

// Restitution that a given gamma_n produces (the forward problem; used by the inversion and tests).
double restitution_for_damping(double gamma_n);

// Dimensionless Hertz contact duration for gamma_n (multiply by (m*^2/(K^2 v0))^{1/5},
// K = 4/3 E* sqrt(R*), to get seconds).
double contact_duration_dimensionless(double gamma_n);

} // namespace rolldem
