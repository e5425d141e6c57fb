#pragma once

#include <functional>
#include <string>

#include "sim/core/particles.hpp"
#include "sim/run/config.hpp"

namespace sphlab::ic {

struct RelaxSettings {
  // Stop once E_kin / |E_pot| is below this, after at least `min_dynamical_times`.
  double kinetic_ratio = 1e-4;
  double min_dynamical_times = 3;
  // Bounds: a body that has not settled within either has an unstable set-up.
  double max_dynamical_times = 30;
  long max_steps = 100000;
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
  double kinetic_ratio = 0;   // E_kin / |E_pot| now (at the end, on return)
  long steps = 0;
  bool converged = false;
  // Why it did not converge: the driver's diagnosis (a state gone non-finite, a collapsed
  // step), or the bound it reached; empty when converged.
  std::string failure;
};

// Called after every step of a relaxation with the report so far.
using RelaxProgress = std::function<void(const RelaxReport&)>;

// Lets an isolated self-gravitating body settle into hydrostatic equilibrium with a damped
// integration (thesis §9.2: "let an unordered collection of particles collapse under their own
// gravity with a dampened integrator"). On return the body is at rest, centred on the origin,
// with relaxed smoothing lengths and internal energies.
RelaxReport relax_body(Particles& body, PhysicsConfig physics, double radius,
                       const RelaxSettings& settings, const RelaxProgress& progress = {});

}  // namespace sphlab::ic
