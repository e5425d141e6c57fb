#include "sim/ic/relax.hpp"

#include <cmath>
#include <limits>

#include "sim/ic/sphere.hpp"
#include "sim/run/simulation.hpp"

namespace sphlab::ic {

RelaxReport relax_body(Particles& body, PhysicsConfig physics, double radius,
                       const RelaxSettings& settings) {
  double mass = 0;
  for (const double m : body.mass) mass += m;
  RelaxReport report;
  report.dynamical_time = std::sqrt(radius * radius * radius / (physics.gravity.G * mass));
  physics.damping_time = settings.damping_dynamical_times * report.dynamical_time;
  physics.gravity.enabled = true;
  physics.sinks.enabled = false;  // a body settling into equilibrium must not collapse into sinks
  // Every particle settles: global steps, so that each step's diagnostics are exact.
  if (auto* leapfrog = std::get_if<LeapfrogIntegrator>(&physics.integrator)) leapfrog->block = false;

  Simulation sim(physics, std::move(body), {});
  sim.initialise(true);
  const double t_min = settings.min_dynamical_times * report.dynamical_time;
  const double t_max = settings.max_dynamical_times * report.dynamical_time;
  while (sim.time() < t_max) {
    sim.step(std::numeric_limits<double>::infinity());
    const Diagnostics d = sim.diagnostics();
    report.kinetic_ratio = d.kinetic_energy / std::abs(d.potential_energy);
    if (sim.time() >= t_min && report.kinetic_ratio < settings.kinetic_ratio) {
      report.converged = true;
      break;
    }
  }
  report.time = sim.time();
  report.steps = sim.steps();

  body = std::move(sim.gas());
  const Vec3 centre = centre_of_mass(body);
  for (std::size_t i = 0; i < body.size(); ++i) {
    body.position[i] -= centre;
    body.velocity[i] = Vec3::Zero();
    body.acceleration[i] = body.previous_acceleration[i] = Vec3::Zero();
    body.internal_energy_rate[i] = body.previous_internal_energy_rate[i] = 0;
  }
  return report;
}

}  // namespace sphlab::ic
