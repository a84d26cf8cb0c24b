// The time-step scale of a Hertz contact.
#pragma once

namespace rolldem {

// Rayleigh wave time pi r sqrt(rho/G) / (0.1631 nu + 0.8766), G = E / (2(1 + nu)), of a sphere
// of radius r: the standard DEM stability scale (dt = "auto" takes a fraction of its minimum).
double rayleigh_time(double radius, double density, double youngs_modulus, double poisson_ratio);

} // namespace rolldem
