#pragma once

namespace sphlab::analytic {

// The free-fall time of a uniform sphere of density rho released from rest without pressure:
//   t_ff = (3 pi / (32 G rho))^(1/2)  (Carroll & Ostlie, An Introduction to Modern Astrophysics,
// 2nd ed., §12.2). It does not depend on the radius: every shell arrives at the centre together.
double free_fall_time(double density, double G);

// Pressureless homologous collapse of a uniform sphere from rest at radius R0 (the same source).
// Each shell follows the parametric cycloid
//   R / R0 = cos^2 beta,   t / t_ff = (2 / pi) (beta + sin beta cos beta),   0 <= beta <= pi / 2,
// from energy conservation dR/dt = -(2 G M (1/R - 1/R0))^(1/2). Functions of tau = t / t_ff in
// [0, 1] (outside it they throw std::domain_error).

// R(t) / R0, by inverting the parametric time with GSL's Brent solver.
double collapse_radius_fraction(double tau);
// (dR/dt) t_ff / R0 = -(pi / 2) tan beta: zero at the start, -infinity at tau = 1.
double collapse_velocity_fraction(double tau);
// The inverse of collapse_radius_fraction: t / t_ff at which a shell is at R / R0 = fraction
// (in [0, 1]), from the parametric time with cos beta = fraction^(1/2).
double collapse_time_fraction(double radius_fraction);

}  // namespace sphlab::analytic
