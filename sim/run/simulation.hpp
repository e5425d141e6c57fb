#pragma once

#include <span>
#include <vector>

#include "sim/core/active_set.hpp"
#include "sim/core/particles.hpp"
#include "sim/run/config.hpp"
#include "sim/run/diagnostics.hpp"
#include "sim/run/phase_times.hpp"
#include "sim/timestep/individual_step.hpp"
#include "sim/timestep/time_bins.hpp"
#include "sim/tree/neighbours.hpp"
#include "sim/tree/octree.hpp"

namespace sphlab {

// Advances gas particles and point masses with the modules the configuration turns on.
// A step: move the particles (Beeman's predictor, or the leapfrog's drift), then for the
// particles whose step ends now (all of them with global steps): new h by eq. 49, octree,
// neighbours, density, EOS, pressure and viscous forces with heating, gravity; then correct
// (Beeman) or kick (leapfrog), form sinks and accrete, and choose the next time steps.
//
// With block steps (LeapfrogIntegrator::block) time advances in cycles of allowed_dt(): every
// particle steps a power-of-two division of the cycle (timestep/time_bins.hpp) and a call to
// step() goes to the next tick at which some particle's step ends. Particles between kicks
// carry what integrators/leapfrog.hpp describes (drifted positions; predicted velocity,
// internal energy and density; pressure and sound speed from the EOS of those whenever an active
// particle has them as neighbours).
class Simulation {
 public:
  // Throws std::invalid_argument for a periodic domain with gravity or point masses, or
  // without a box.
  Simulation(PhysicsConfig config, Particles gas, std::vector<PointMass> points);

  // Relaxes the smoothing lengths to the target neighbour number (thesis §7.1, Figure 11) and
  // evaluates the first forces and time steps. With `internal_energy_from_eos`, each particle's u
  // starts at the EOS's cold/compression energy for its SPH density. Returns the relaxation
  // sweeps used.
  int initialise(bool internal_energy_from_eos = false, int max_relaxation_sweeps = 30);

  // Advances to the next time at which some particles' steps end; returns how far. With global
  // steps that is one step of min(allowed_dt(), dt_cap). With block steps it is one sub-step of
  // a cycle; when the particles are synchronised a new cycle of min(allowed_dt(), dt_cap) begins
  // (inside a cycle dt_cap is not used).
  double step(double dt_cap);

  // Whether every particle's step has ended at the current time: always with global steps, at
  // the end of each cycle with block steps. diagnostics() is exact only then.
  bool synchronised() const { return !in_cycle_; }
  // The longest the next synchronised step (a global step, a block cycle) may be.
  double allowed_dt() const;
  // The smallest step any particle's limiters allow now (for the collapse check).
  double smallest_step() const;
  // What limits gas particle i's step now (eq. 56, 58, 59 before the Courant number), from the
  // state its last force evaluation left: says which physics sets the steps.
  timestep::StepLimits step_limits(std::size_t i) const;

  Diagnostics diagnostics() const;
  double time() const { return time_; }
  void set_time(double t) { time_ = t; }
  long steps() const { return steps_; }
  // Gas particles whose forces the last step evaluated.
  std::size_t last_active() const { return last_active_; }
  // Time bins holding gas particles now (1 with global steps).
  int occupied_bins() const;
  // Particles per bin of their own allowed step (thesis Figure 14): index k counts those whose
  // time_step is at least cycle_length() / 2^k and below twice that (bin 0: all longer steps).
  std::vector<std::size_t> step_histogram() const;
  // The length of the current block cycle (s): bin k steps cycle_length() / 2^k; and the tick
  // of the cycle the particles stand at (Particles::step_begin and step_end count these).
  double cycle_length() const { return cycle_length_; }
  timestep::Tick current_tick() const { return now_; }
  const Particles& gas() const { return gas_; }
  Particles& gas() { return gas_; }
  const std::vector<PointMass>& points() const { return points_; }
  std::vector<PointMass>& points() { return points_; }
  const PhysicsConfig& config() const { return config_; }
  timestep::Limits limits() const { return limits_; }
  double last_dt() const { return dt_previous_; }
  std::size_t accreted_particles() const { return accreted_particles_; }
  std::size_t sinks_formed() const { return sinks_formed_; }
  // Wall seconds spent in each phase of step() since construction or reset_phase_times().
  const PhaseTimes& phase_times() const { return phases_; }
  void reset_phase_times() { phases_.reset(); }
  // What sink formation and accretion did to the totals, the largest change over all steps so
  // far: of total mass (relative to it) and of linear momentum (relative to sum m|v|), summing
  // the point masses and the gas they absorbed before and after each merge. Round-off only:
  // absorb() moves mass and momentum, it does not make them (sinks/accretion.hpp).
  struct AccretionBalance {
    double mass = 0;
    double momentum = 0;
  };
  AccretionBalance accretion_balance() const { return accretion_balance_; }

  // What the next step depends on besides the particles, the point masses and the
  // configuration, at a synchronised state: what a checkpoint stores beside them. The tree and
  // neighbour lists are not in it: resume() rebuilds what the uninterrupted run would have.
  struct SteppingState {
    double time = 0, dt_previous = 0;
    long steps = 0;
    std::size_t last_active = 0;
    double potential_energy = 0, accreted_energy = 0;
    std::size_t accreted_particles = 0, sinks_formed = 0;
    AccretionBalance accretion_balance;
    timestep::Limits limits;
    double cycle_start = 0, cycle_length = 0, tick_seconds = 0;
    timestep::Tick now = 0;
    double point_step = 0;
    int point_bin = 0;
    // Whether the tree holds every particle: it was built over these very positions by the
    // step that ended here (each synchronised step ends with a rebuild), unless accretion has
    // removed particles since, which makes the next step rebuild it.
    bool tree_current = false;
  };
  // Throws std::logic_error unless synchronised().
  SteppingState stepping_state() const;
  // Continues, instead of initialise(), from a state saved by stepping_state() with the
  // particles and point masses given to the constructor in the order they were saved. The tree
  // is rebuilt over those positions when it was current: Morton order sorted again is itself,
  // so that is the tree the uninterrupted run has, and the steps that follow equal its steps to
  // the bit at the same thread count.
  void resume(const SteppingState& state);

 private:
  bool leapfrog() const { return std::holds_alternative<LeapfrogIntegrator>(config_.integrator); }
  bool block_steps() const;
  bool hydro_on() const { return config_.hydro.enabled && gas_.size() > 0; }
  bool grad_h() const { return config_.hydro.formulation == hydro::Formulation::grad_h; }
  hydro::Viscosity viscosity() const;
  // A viscosity switch evolves each particle's alpha (hydro/viscosity_switch.hpp).
  bool switch_on() const;
  double softening() const { return config_.gravity.enabled ? config_.gravity.softening : 0.0; }
  // The scene's smoothing settings, with h at most Domain::max_support() in a periodic box.
  smoothing::Settings smoothing_settings() const;
  // Moves the gas back into a periodic box after the positions changed.
  void wrap_positions();

  double step_beeman(double dt_cap);
  double step_leapfrog(double dt_cap);
  void begin_cycle(double dt_cap);
  timestep::Tick next_tick() const;
  void assign_steps();
  void assign_bins();

  void update_tree(bool everyone_active);
  // Every pair within max(radius_i, radius_j), the smoothing lengths by default.
  void find_neighbours(std::span<const double> radius = {});
  // The grad-h formulation: the neighbour lists and the joint solve of h, rho and Omega for the
  // active particles (hydro/grad_h.hpp), searching again at most `searches` - 1 times.
  void solve_smoothing_lengths(int searches);
  void refresh_inactive_neighbours();
  void compute_forces(bool adapt_smoothing);
  void form_sinks_and_accrete();
  void check_accretion_balance(const std::vector<PointMass>& points_before);
  void update_limits();
  void update_point_step();

  PhysicsConfig config_;
  Particles gas_;
  std::vector<PointMass> points_;
  tree::Octree tree_;
  Particles::PermuteScratch permute_scratch_;  // gas_.permute's arrays, reused at each rebuild
  tree::NeighbourLists neighbours_;
  gravity::Workspace gravity_workspace_;
  ActiveSet active_;
  double time_ = 0;
  double dt_previous_ = 0;
  long steps_ = 0;
  std::size_t last_active_ = 0;
  double potential_energy_ = 0;
  double accreted_energy_ = 0;
  std::size_t accreted_particles_ = 0;
  std::size_t sinks_formed_ = 0;
  AccretionBalance accretion_balance_;
  PhaseTimes phases_;
  timestep::Limits limits_;  // Beeman's global limits (eq. 55, 58, 59)

  // Leapfrog: the current cycle, from cycle_start_ for cycle_length_ seconds, at tick now_.
  bool in_cycle_ = false;
  double cycle_start_ = 0, cycle_length_ = 0, tick_seconds_ = 0;
  timestep::Tick now_ = 0;
  double point_step_ = 0;  // the point masses' smallest step (s)
  int point_bin_ = 0;      // and its bin: they are kicked at least that often
  // Scratch, kept between steps.
  std::vector<double> neighbour_steps_;
  std::vector<char> flags_;
  std::vector<std::uint32_t> listed_;
  std::vector<double> search_radius_;  // grad-h: the radius each list was searched with
  std::vector<char> beyond_list_;      // grad-h: roots past their list's radius
  ActiveSet retry_;
};

}  // namespace sphlab
