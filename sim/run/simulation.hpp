#pragma once

#include <vector>

#include "sim/core/particles.hpp"
#include "sim/run/config.hpp"
#include "sim/tree/neighbours.hpp"
#include "sim/tree/octree.hpp"

namespace sphlab {

// Conserved quantities and health of the state, all SI.
struct Diagnostics {
  double time = 0;
  double dt = 0;
  double kinetic_energy = 0;
  double internal_energy = 0;
  double potential_energy = 0;
  double accreted_energy = 0;  // removed with gas absorbed by point masses, cumulative
  double total_energy() const { return kinetic_energy + internal_energy + potential_energy; }
  // What the discretisation conserves: the energy now plus what accretion took out.
  double conserved_energy() const { return total_energy() + accreted_energy; }
  Vec3 momentum = Vec3::Zero();
  Vec3 angular_momentum = Vec3::Zero();  // about the origin, point-mass spins included
  double mean_neighbours = 0;
  double min_smoothing_length = 0;
  double max_smoothing_length = 0;
  double max_density = 0;
};

// Advances gas particles and point masses with the modules the configuration turns on.
// The step: predict, then (new h by eq. 49, octree, neighbours, density, EOS, pressure and
// viscous forces with heating, gravity), then correct and choose the next time step.
class Simulation {
 public:
  Simulation(PhysicsConfig config, Particles gas, std::vector<PointMass> points);

  // Relaxes the smoothing lengths to the target neighbour number (thesis §7.1, Figure 11) and
  // evaluates the first forces. With `internal_energy_from_eos`, each particle's u starts at
  // the EOS's cold/compression energy for its SPH density. Returns the relaxation sweeps used.
  int initialise(bool internal_energy_from_eos = false, int max_relaxation_sweeps = 30);

  // Takes one step of at most `dt_cap` seconds; returns the step taken.
  double step(double dt_cap);

  // The time step the limiters allow now (thesis §7.2).
  double allowed_dt() const;

  Diagnostics diagnostics() const;
  double time() const { return time_; }
  void set_time(double t) { time_ = t; }
  long steps() const { return steps_; }
  const Particles& gas() const { return gas_; }
  Particles& gas() { return gas_; }
  const std::vector<PointMass>& points() const { return points_; }
  std::vector<PointMass>& points() { return points_; }
  const PhysicsConfig& config() const { return config_; }
  timestep::Limits limits() const { return limits_; }
  double last_dt() const { return dt_previous_; }
  std::size_t accreted_particles() const { return accreted_particles_; }

 private:
  void compute_forces(bool adapt_smoothing);
  void build_tree();
  void update_limits();
  void find_neighbours();

  PhysicsConfig config_;
  Particles gas_;
  std::vector<PointMass> points_;
  tree::Octree tree_;
  tree::NeighbourLists neighbours_;
  gravity::Workspace gravity_workspace_;
  double time_ = 0;
  double dt_previous_ = 0;
  long steps_ = 0;
  double potential_energy_ = 0;
  double accreted_energy_ = 0;
  std::size_t accreted_particles_ = 0;
  timestep::Limits limits_;
};

}  // namespace sphlab
