#pragma once

// The bodies the cases start from, in units G = M = R = 1 (the body's mass and radius), so that
// times are in units of t_dyn = (R^3 / (G M))^(1/2).
#include "sim/analytic/lane_emden.hpp"
#include "sim/core/particles.hpp"
#include "sim/run/config.hpp"
#include "validate/cases/context.hpp"

namespace sphlab::validation {

inline constexpr double unit_G = 1.0;

// The mean initial smoothing length of a body of N particles and radius R at the target
// neighbour number: h0 = R (N_target / N)^(1/3) (ic::lattice_sphere's start).
double mean_initial_smoothing(std::size_t particles, double radius = 1.0,
                              double target_neighbours = 57);

// Plummer softening of the cases: a tenth of the mean initial smoothing length, so that gravity
// is resolved ten times finer than pressure and a case measures the hydrodynamics (ε -> 0
// changes the polytropes' density errors by less than a tenth; ε = h, the thesis's §6.1 rule,
// weakens a star's central gravity so much that an N = 1000 n = 1 star swells by 20 %).
double case_softening(std::size_t particles, double radius = 1.0);

// The Lane-Emden star of index n with M = R = 1: K from the radius.
analytic::Polytrope unit_polytrope(double index);

// The physics a star of index n is relaxed and run with: SPH with the given kernels, fmm
// gravity (theta 0.34) with case_softening, Beeman at C = 0.3, and
//  n = 1, 1.5: the polytropic EOS P = K rho^(1 + 1/n) (thesis eq. 35), stable for
//    gamma = 1 + 1/n > 4/3;
//  n = 3: an ideal gas with gamma = 5/3 carrying the n = 3 structure (the Eddington standard
//    model), because with P = K rho^(4/3) the star's total energy is zero for every radius
//    (E = (3 gamma - 4) / (3 (gamma - 1)) W = 0, Chandrasekhar 1939 ch. IV): neutrally stable, it
//    drifts in radius with any error at all.
// With Fault::weak_pressure the pressure is 20 % low; with Fault::strong_gravity G is 1.2.
PhysicsConfig star_physics(double index, std::size_t particles,
                           const kernels::KernelSelection& kernels, Fault fault);

// Builds the star: lattice sphere mapped to the Lane-Emden mass profile, relaxed with drag
// (ic::relax_body: stops once E_kin / |E_pot| < 1e-4 after at least 3 t_dyn, at most 30); for
// the ideal gas with the profile's thermal energy u(m) = P / ((gamma - 1) rho) re-imposed each
// step in the mass coordinate.
RelaxedStar build_relaxed_star(const StarRecipe& recipe, Fault fault);

// A uniform sphere of mass 1 and radius 1 from the lattice, at rest, not relaxed.
Particles uniform_sphere(std::size_t particles, std::uint64_t seed = 1);

// What the runs apply on top of a case's physics: the drag fault.
PhysicsConfig run_physics(const PhysicsConfig& relaxed, Fault fault);

}  // namespace sphlab::validation
