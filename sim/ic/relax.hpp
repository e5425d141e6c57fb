#pragma once

#include <functional>

#include "sim/core/particles.hpp"
#include "sim/run/config.hpp"

namespace sphlab::ic {

struct RelaxSettings {
  // Stop once E_kin / |E_pot| is below this, after at least `min_dynamical_times`.
  double kinetic_ratio = 1e-4;
  double min_dynamical_times = 3;
  double max_dynamical_times = 30;
  double damping_dynamical_times = 1;  // drag time scale, in units of t_dyn
  // For an EOS whose pressure depends on u (ideal gas): the body's thermal structure, u as a
  // function of the enclosed-mass fraction m and the particle's density, re-imposed after every
  // step so that the body settles with that structure in its mass coordinate (as Phantom's
  // relaxation holds a star's entropy profile, Lau et al. 2022, MNRAS 512, 5435, appendix C).
  // Empty: u follows the EOS (barotropic) or the energy equation.
  std::function<double(double mass_fraction, double density)> internal_energy_profile;
};

struct RelaxReport {
  double dynamical_time = 0;  // t_dyn = sqrt(R^3 / (G M)), s
  double time = 0;            // relaxation time used, s
  double kinetic_ratio = 0;   // E_kin / |E_pot| at the end
  long steps = 0;
  bool converged = false;
};

// Lets an isolated self-gravitating body settle into hydrostatic equilibrium with a damped
// integration (thesis §9.2: "let an unordered collection of particles collapse under their own
// gravity with a dampened integrator"). On return the body is at rest, centred on the origin,
// with relaxed smoothing lengths and internal energies.
RelaxReport relax_body(Particles& body, PhysicsConfig physics, double radius,
                       const RelaxSettings& settings);

}  // namespace sphlab::ic
