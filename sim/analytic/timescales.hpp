#pragma once

namespace sphlab::analytic {

// The dynamical time of a body of mass M and radius R: t_dyn = (R^3 / (G M))^(1/2), the time scale
// on which it reacts to a loss of hydrostatic equilibrium (Kippenhahn, Weigert & Weiss, Stellar
// Structure and Evolution, 2nd ed., §2.4, the hydrostatic time scale). Other books put other
// factors of order one in front.
// For a uniform sphere the free-fall time is (pi / (2 sqrt 2)) t_dyn = 1.11 t_dyn.
double dynamical_time(double radius, double mass, double G);

// Kepler's third law for a circular two-body orbit of separation a:
//   P = 2 pi (a^3 / (G (M1 + M2)))^(1/2),
// and the relative speed on it, v = (G (M1 + M2) / a)^(1/2).
double circular_orbit_period(double separation, double total_mass, double G);
double circular_orbit_speed(double separation, double total_mass, double G);

}  // namespace sphlab::analytic
