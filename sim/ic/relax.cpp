#include "sim/ic/relax.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "sim/ic/sphere.hpp"
#include "sim/run/driver.hpp"

namespace sphlab::ic {

namespace {

// u_i = profile(m_i, rho_i), m_i the fraction of the mass closer to the centre of mass than
// particle i (counted at its middle, so that the centre is 1/(2N) and the surface 1 - 1/(2N)).
void impose_internal_energy(Particles& p, const RelaxSettings& settings) {
  const Vec3 centre = centre_of_mass(p);
  std::vector<std::uint32_t> order(p.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return (p.position[a] - centre).squaredNorm() < (p.position[b] - centre).squaredNorm();
  });
  double mass = 0;
  for (const double m : p.mass) mass += m;
  double inside = 0;
  for (const std::uint32_t i : order) {
    const double fraction = (inside + 0.5 * p.mass[i]) / mass;
    p.internal_energy[i] = settings.internal_energy_profile(fraction, p.density[i]);
    inside += p.mass[i];
  }
}

}  // namespace

RelaxReport relax_body(Particles& body, PhysicsConfig physics, double radius,
                       const RelaxSettings& settings, const RelaxProgress& progress) {
  double mass = 0;
  for (const double m : body.mass) mass += m;
  RelaxReport report;
  report.dynamical_time = std::sqrt(radius * radius * radius / (physics.gravity.G * mass));
  physics.damping_time = settings.damping_dynamical_times * report.dynamical_time;
  physics.gravity.enabled = true;
  physics.sinks.enabled = false;  // a body settling into equilibrium must not collapse into sinks
  physics.domain = {};            // a body settles alone, in open space, under its own gravity
  // Every particle settles: global steps, so that each step's diagnostics are exact.
  if (auto* leapfrog = std::get_if<LeapfrogIntegrator>(&physics.integrator)) leapfrog->block = false;

  Simulation sim(physics, std::move(body), {});
  sim.initialise(true);
  const bool impose = static_cast<bool>(settings.internal_energy_profile);
  if (impose) {
    impose_internal_energy(sim.gas(), settings);
    sim.initialise();  // forces from the imposed u
  }
  const double t_min = settings.min_dynamical_times * report.dynamical_time;
  const double t_max = settings.max_dynamical_times * report.dynamical_time;
  Observer observer;
  observer.on_step = [&](Simulation& s, const StepRecord& step) {
    if (impose) impose_internal_energy(s.gas(), settings);
    const Diagnostics d = s.diagnostics();
    report.kinetic_ratio = d.kinetic_energy / std::abs(d.potential_energy);
    report.converged = s.time() >= t_min && report.kinetic_ratio < settings.kinetic_ratio;
    report.time = s.time();
    report.steps = step.step;
    if (progress) progress(report);
    return report.converged || step.step >= settings.max_steps ? Verdict::stop : Verdict::go_on;
  };
  // The drag takes energy out by design: no energy bound, but a state gone non-finite or a
  // collapsed step ends the relaxation.
  const DriveOutcome outcome =
      drive(sim, {.end = t_max, .landing = Schedule::Landing::none},
            {.max_energy_error = std::numeric_limits<double>::infinity()}, observer);
  if (!outcome.stable())
    report.failure = outcome.diagnosis;
  else if (!report.converged)
    report.failure = fmt::format(
        "E_kin/|E_pot| = {:.2g} after {:.3g} dynamical times and {} steps (the bounds: {:g} "
        "dynamical times, {} steps; it must fall below {:g})",
        report.kinetic_ratio, sim.time() / report.dynamical_time, sim.steps(),
        settings.max_dynamical_times, settings.max_steps, settings.kinetic_ratio);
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
