#pragma once

// What the cases measure on a particle set: profiles against Lane-Emden, Lagrangian radii,
// central densities, the mass still bound to a body, nearest-neighbour statistics.
#include <cstddef>
#include <vector>

#include "sim/analytic/lane_emden.hpp"
#include "sim/core/particles.hpp"

namespace sphlab::validation {

// Indices sorted by distance from the centre of mass.
std::vector<std::size_t> radial_order(const Particles& p);

// The radius of the analytic star that encloses this fraction of its mass (bisection).
double radius_enclosing(const analytic::PolytropeProfile& profile, double mass_fraction);

// Phantom's measure of a relaxed star (relax_star.f90, Price et al. 2018): the rms over the
// particles of rho_i - rho_LE(m_i), with m_i the particle's enclosed-mass coordinate, divided by
// the central density rho_c: [ (1/N) sum_i (rho_i - rho_LE(m_i))^2 ]^(1/2) / rho_c. Comparing at
// the mass coordinate rather than the radius counts a misplaced shell once, and dividing by rho_c
// keeps the surface, where both densities go to zero, from dominating.
double rms_density_error(const Particles& p, const analytic::PolytropeProfile& profile);

// Binned SPH density against radius (equal-mass bins): mean r and mean rho of each bin.
struct Profile {
  std::vector<double> radius, density;
};
Profile binned_density(const Particles& p, std::size_t bins);

// The radius about the centre of mass that holds this fraction of the mass.
double lagrangian_radius(const Particles& p, double mass_fraction);

// Mean SPH density of the innermost 2 % of the mass about the centre of mass (at least 8
// particles): a central density that one particle's noise does not move.
double central_density(const Particles& p);

// The fraction of the mass still bound to the body: starting from the particles within
// `seed_radius` of the lowest-potential particle of the set's own gravity, repeatedly keeps those
// whose energy relative to the bound set, (1/2)|v - v_cm|^2 + phi_set(x), is negative, until the
// set stops changing. Self-gravity only, Plummer-softened like the simulation, O(N^2) per pass.
double bound_mass_fraction(const Particles& p, double G, double softening, double seed_radius);

// For each particle, the distance to its nearest neighbour over the local mean spacing
// (m_i / rho_i)^(1/3). About 0.9 - 1.1 in a settled fluid; pairs show as values near 0.
std::vector<double> nearest_neighbour_ratios(const Particles& p);

// The fraction of particles whose nearest neighbour belongs to another body: how far two bodies'
// particles have interpenetrated.
double cross_body_fraction(const Particles& p);

// A histogram of values in [lo, hi) with `bins` bins: counts as fractions of all values.
struct Histogram {
  std::vector<double> centre, fraction;
};
Histogram histogram(const std::vector<double>& values, double lo, double hi, std::size_t bins);

// Mean and standard deviation.
struct Spread {
  double mean = 0, deviation = 0;
};
Spread spread(const std::vector<double>& values);

// Least-squares slope of log y against log x.
double log_log_slope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace sphlab::validation
