#include "sim/run/simulation.hpp"

#include <algorithm>
#include <limits>

#include "sim/gravity/point_masses.hpp"
#include "sim/hydro/density.hpp"
#include "sim/hydro/forces.hpp"
#include "sim/integrators/beeman.hpp"
#include "sim/sinks/accretion.hpp"

namespace sphlab {

Simulation::Simulation(PhysicsConfig config, Particles gas, std::vector<PointMass> points)
    : config_(std::move(config)), gas_(std::move(gas)), points_(std::move(points)) {}

void Simulation::build_tree() { gas_.permute(tree_.build(gas_.position, config_.leaf_size)); }

void Simulation::find_neighbours() {
  build_tree();
  tree::find_neighbours(tree_, gas_.position, gas_.smoothing_length, neighbours_);
}

int Simulation::initialise(bool internal_energy_from_eos, int max_relaxation_sweeps) {
  int sweeps = 0;
  if (config_.hydro.enabled && gas_.size() > 0) {
    // Figure 11: from any starting h, eq. (49) reaches the target neighbour number in a few
    // sweeps. Counts are integers, so single particles keep stepping between neighbouring
    // counts (a change of ~0.3% for one neighbour at N = 57), and on a lattice, whose
    // neighbours come in shells, some never settle; converged means the mean change of h per
    // sweep is below 0.3%.
    while (sweeps < max_relaxation_sweeps) {
      find_neighbours();
      hydro::compute_density(config_.hydro.kernels.density, gas_, neighbours_);
      ++sweeps;
      if (smoothing::adapt_smoothing_lengths(gas_, config_.hydro.smoothing).mean < 3e-3) break;
    }
    if (internal_energy_from_eos) {
      find_neighbours();
      hydro::compute_density(config_.hydro.kernels.density, gas_, neighbours_);
      for (std::size_t i = 0; i < gas_.size(); ++i)
        gas_.internal_energy[i] =
            eos::initial_internal_energy(config_.eos, gas_.density[i], gas_.internal_energy[i]);
    }
  }
  compute_forces(false);
  update_limits();
  return sweeps;
}

void Simulation::compute_forces(bool adapt_smoothing) {
  const HydroConfig& hydro_config = config_.hydro;
  if (hydro_config.enabled && gas_.size() > 0) {
    if (adapt_smoothing) smoothing::adapt_smoothing_lengths(gas_, hydro_config.smoothing);
    find_neighbours();
    hydro::compute_density(config_.hydro.kernels.density, gas_, neighbours_);
    eos::evaluate(config_.eos, gas_.density, gas_.internal_energy, gas_.pressure,
                  gas_.sound_speed);
    hydro::Viscosity viscosity = hydro_config.viscosity;
    if (!hydro_config.viscosity_enabled) viscosity.alpha = viscosity.beta = 0;
    hydro::compute_hydro_forces(hydro_config.kernels.gradient, gas_, neighbours_, viscosity);
  } else {
    std::fill(gas_.acceleration.begin(), gas_.acceleration.end(), Vec3::Zero());
    std::fill(gas_.internal_energy_rate.begin(), gas_.internal_energy_rate.end(), 0.0);
  }
  std::fill(gas_.potential.begin(), gas_.potential.end(), 0.0);
  for (auto& point : points_) point.acceleration = Vec3::Zero();

  potential_energy_ = 0;
  const GravityConfig& gravity = config_.gravity;
  if (gravity.enabled) {
    const bool tree_needed = !std::holds_alternative<gravity::DirectSettings>(gravity.method);
    if (tree_needed && !(hydro_config.enabled && gas_.size() > 0)) build_tree();
    gravity::self_gravity(gravity.method, tree_, gas_.position, gas_.mass, gravity.softening,
                          gravity.G, gas_.acceleration, gas_.potential, gravity_workspace_);
    double self_energy = 0;  // (1/2) sum m phi: each pair once
    for (std::size_t i = 0; i < gas_.size(); ++i) self_energy += 0.5 * gas_.mass[i] * gas_.potential[i];
    const double pair_energy =
        gravity::point_mass_gravity(gas_, points_, gravity.softening, gravity.G);
    double total = 0;  // gas potentials now include the point masses: count those pairs once
    for (std::size_t i = 0; i < gas_.size(); ++i) total += gas_.mass[i] * gas_.potential[i];
    potential_energy_ = total - self_energy + pair_energy;
  }

  if (config_.damping_time > 0) {
    const double rate = 1.0 / config_.damping_time;
    for (std::size_t i = 0; i < gas_.size(); ++i) gas_.acceleration[i] -= rate * gas_.velocity[i];
  }
}

void Simulation::update_limits() {
  const double softening = config_.gravity.enabled ? config_.gravity.softening : 0.0;
  limits_ = timestep::global_limits(gas_, config_.hydro.viscosity, config_.hydro.enabled,
                                    softening, config_.timestep);
}

double Simulation::allowed_dt() const {
  const auto& settings = config_.timestep;
  if (settings.fixed_dt > 0) return settings.fixed_dt;
  double dt = limits_.smallest();
  if (settings.max_dt > 0) dt = std::min(dt, settings.max_dt);
  return dt;
}

double Simulation::step(double dt_cap) {
  const double dt = std::min(allowed_dt(), dt_cap);
  integrators::beeman_predict(gas_, points_, dt, dt_previous_);
  time_ += dt;
  compute_forces(true);
  integrators::beeman_correct(gas_, points_, dt);
  if (config_.gravity.enabled) {
    const sinks::AccretionResult accreted =
        sinks::accrete(gas_, points_, config_.gravity.softening, config_.gravity.G);
    accreted_energy_ += accreted.energy_removed;
    accreted_particles_ += accreted.absorbed;
  }
  dt_previous_ = dt;
  ++steps_;
  update_limits();
  return dt;
}

Diagnostics Simulation::diagnostics() const {
  Diagnostics d;
  d.time = time_;
  d.dt = dt_previous_;
  d.potential_energy = potential_energy_;
  d.accreted_energy = accreted_energy_;
  d.min_smoothing_length = std::numeric_limits<double>::infinity();
  double neighbours = 0;
  for (std::size_t i = 0; i < gas_.size(); ++i) {
    const double m = gas_.mass[i];
    const Vec3& v = gas_.velocity[i];
    d.kinetic_energy += 0.5 * m * v.squaredNorm();
    d.internal_energy += m * gas_.internal_energy[i];
    d.momentum += m * v;
    d.angular_momentum += m * gas_.position[i].cross(v);
    neighbours += gas_.neighbour_count[i];
    d.min_smoothing_length = std::min(d.min_smoothing_length, gas_.smoothing_length[i]);
    d.max_smoothing_length = std::max(d.max_smoothing_length, gas_.smoothing_length[i]);
    d.max_density = std::max(d.max_density, gas_.density[i]);
  }
  for (const auto& point : points_) {
    if (point.fixed) continue;
    d.kinetic_energy += 0.5 * point.mass * point.velocity.squaredNorm();
    d.momentum += point.mass * point.velocity;
    d.angular_momentum += point.mass * point.position.cross(point.velocity) + point.spin;
  }
  if (gas_.size() > 0) d.mean_neighbours = neighbours / static_cast<double>(gas_.size());
  else d.min_smoothing_length = 0;
  return d;
}

}  // namespace sphlab
