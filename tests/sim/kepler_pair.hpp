// Two gravitating particles on an eccentric Kepler orbit (hydro off), for the integrator tests.
#pragma once

#include <cmath>

#include "common/constants.hpp"
#include "sim/run/simulation.hpp"

namespace sphlab::testing {

using constants::pi;

// Unit masses, G = 1, semi-major axis 1, eccentricity 0.5, started at apocentre; fixed steps of
// one `steps_per_orbit`-th of the period.
inline Simulation kepler_pair(Integrator integrator, double steps_per_orbit) {
  PhysicsConfig physics;
  physics.hydro.enabled = false;
  physics.gravity.G = 1.0;
  physics.gravity.softening = 0.0;
  physics.gravity.method = gravity::DirectSettings{};
  physics.integrator = integrator;
  const double total_mass = 2, a = 1, e = 0.5;
  physics.timestep.fixed_dt = 2 * pi * std::sqrt(a * a * a / total_mass) / steps_per_orbit;
  Particles p;
  p.resize(2);
  const double apo = a * (1 + e);
  const double speed = std::sqrt(total_mass * (1 - e) / (a * (1 + e)));  // relative, vis-viva
  p.position[0] = Vec3(-apo / 2, 0, 0);
  p.position[1] = Vec3(apo / 2, 0, 0);
  p.velocity[0] = Vec3(0, -speed / 2, 0);
  p.velocity[1] = Vec3(0, speed / 2, 0);
  p.mass = {1, 1};
  p.smoothing_length = {1, 1};
  p.id = {0, 1};
  Simulation sim(physics, p, {});
  sim.initialise();
  return sim;
}

}  // namespace sphlab::testing
