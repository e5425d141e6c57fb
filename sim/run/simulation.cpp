#include "sim/run/simulation.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sim/gravity/point_masses.hpp"
#include "sim/hydro/density.hpp"
#include "sim/hydro/forces.hpp"
#include "sim/hydro/velocity_gradient.hpp"
#include "sim/integrators/beeman.hpp"
#include "sim/integrators/leapfrog.hpp"
#include "sim/sinks/accretion.hpp"
#include "sim/sinks/formation.hpp"
#include "sim/timestep/individual_step.hpp"

namespace sphlab {

using timestep::Tick;

Simulation::Simulation(PhysicsConfig config, Particles gas, std::vector<PointMass> points)
    : config_(std::move(config)), gas_(std::move(gas)), points_(std::move(points)) {
  const Domain& domain = config_.domain;
  if (!domain.periodic) return;
  if (!(domain.box.array() > 0).all() || !domain.box.allFinite() || !domain.origin.allFinite())
    throw std::invalid_argument("a periodic domain needs finite sides > 0 and a finite origin");
  // Gravity in a periodic box needs Ewald summation (or a periodic mesh), which no gravity
  // method here has; an open-space sum would be wrong near every face.
  if (config_.gravity.enabled)
    throw std::invalid_argument("a periodic domain cannot have gravity (no Ewald summation)");
  if (!points_.empty())
    throw std::invalid_argument("a periodic domain cannot hold point masses (they act by gravity)");
}

smoothing::Settings Simulation::smoothing_settings() const {
  smoothing::Settings settings = config_.hydro.smoothing;
  if (config_.domain.periodic) {
    const double cap = config_.domain.max_support();
    settings.h_max = settings.h_max > 0 ? std::min(settings.h_max, cap) : cap;
    settings.h_min = std::min(settings.h_min, settings.h_max);
  }
  return settings;
}

void Simulation::wrap_positions() {
  if (config_.domain.periodic) wrap_into(config_.domain, gas_.position);
}

Simulation::SteppingState Simulation::stepping_state() const {
  if (in_cycle_) throw std::logic_error("a simulation's state is saved only where it is synchronised");
  return {.time = time_,
          .dt_previous = dt_previous_,
          .steps = steps_,
          .last_active = last_active_,
          .potential_energy = potential_energy_,
          .accreted_energy = accreted_energy_,
          .accreted_particles = accreted_particles_,
          .sinks_formed = sinks_formed_,
          .accretion_balance = accretion_balance_,
          .limits = limits_,
          .cycle_start = cycle_start_,
          .cycle_length = cycle_length_,
          .tick_seconds = tick_seconds_,
          .now = now_,
          .point_step = point_step_,
          .point_bin = point_bin_,
          .tree_current = tree_.size() == gas_.size()};
}

void Simulation::resume(const SteppingState& state) {
  time_ = state.time;
  dt_previous_ = state.dt_previous;
  steps_ = state.steps;
  last_active_ = state.last_active;
  potential_energy_ = state.potential_energy;
  accreted_energy_ = state.accreted_energy;
  accreted_particles_ = state.accreted_particles;
  sinks_formed_ = state.sinks_formed;
  accretion_balance_ = state.accretion_balance;
  limits_ = state.limits;
  in_cycle_ = false;
  cycle_start_ = state.cycle_start;
  cycle_length_ = state.cycle_length;
  tick_seconds_ = state.tick_seconds;
  now_ = state.now;
  point_step_ = state.point_step;
  point_bin_ = state.point_bin;
  active_.select_all(gas_.size());
  if (state.tree_current) update_tree(true);
}

bool Simulation::block_steps() const {
  const auto* leapfrog = std::get_if<LeapfrogIntegrator>(&config_.integrator);
  return leapfrog && leapfrog->block;
}

// With a switch, alpha is alpha_max for the time-step limits (eq. 55-56), the most any
// particle's alpha_i can reach; the pair term takes each particle's own.
hydro::Viscosity Simulation::viscosity() const {
  hydro::Viscosity viscosity = config_.hydro.viscosity;
  const hydro::ViscositySwitch& switch_settings = config_.hydro.viscosity_switch;
  if (switch_settings.on()) {
    viscosity.alpha = switch_settings.alpha_max;
    viscosity.per_particle_alpha = true;
  }
  if (!config_.hydro.viscosity_enabled) {
    viscosity.alpha = viscosity.beta = 0;
    viscosity.per_particle_alpha = false;
  }
  viscosity.conductivity = config_.hydro.conductivity;
  return viscosity;
}

bool Simulation::switch_on() const {
  return hydro_on() && config_.hydro.viscosity_enabled && config_.hydro.viscosity_switch.on();
}

// The tree is rebuilt (the particles re-sorted along the Morton curve) when every particle's
// forces are wanted; for an active subset only its boxes are refit to the drifted positions
// (correct for the neighbour search and the tree walks, cells merely less tight), which saves
// sorting and permuting every array at every sub-step.
void Simulation::update_tree(bool everyone_active) {
  const bool tree_gravity = config_.gravity.enabled &&
                            !std::holds_alternative<gravity::DirectSettings>(config_.gravity.method);
  if (!hydro_on() && !(tree_gravity && gas_.size() > 0)) return;
  if (everyone_active || tree_.size() != gas_.size()) {
    gas_.permute(tree_.build(gas_.position, config_.leaf_size), permute_scratch_);
  } else {
    tree_.refit(gas_.position);
  }
  phases_.lap(Phase::tree);
}

void Simulation::find_neighbours(std::span<const double> radius) {
  tree::find_neighbours(tree_, gas_.position, radius.empty() ? gas_.smoothing_length : radius,
                        neighbours_, active_.is_all() ? nullptr : &active_, config_.domain);
  phases_.lap(Phase::neighbours);
}

namespace {

// The grad-h lists are searched out to h (1 + this) from the last solve, so that the new root
// of a particle whose h grows by less than 2 % since then lies inside its list (a 6 % larger
// search volume); those whose h grows further are searched again (solve_smoothing_lengths).
constexpr double grad_h_search_skin = 0.02;
// The searches a solve may make: each one after the first reaches 1.1 to 2 times as far for the
// particles that need it (hydro::solve_smoothing_length). At the start, from whatever h the
// scene gave, 12 (a factor 3 at the least); in a step 3, so that a particle left alone, whose h
// has no root short of its next neighbours, grows by at most a factor 4 per step (eq. 49 lets
// it double) instead of reaching across the whole gas at once. One that needs more keeps
// the h of its widest list, its sums and Omega taken there, and goes on from it next step.
constexpr int grad_h_initial_searches = 12;
constexpr int grad_h_step_searches = 3;

}  // namespace

// Lists out to search_radius_ = h (1 + skin) for the active particles (their own h for the
// others), the solve, and as often as some root lies past its list: a search out to where the
// solve expects it and a solve of those particles only. The pairs are those within the larger of
// the two search radii, a superset of r_ij <= max(h_i, h_j) that stays symmetric, so the forces
// conserve momentum; the kernels vanish past h, so the extra pairs add nothing to the sums.
void Simulation::solve_smoothing_lengths(int searches) {
  const ActiveSet* active = active_.is_all() ? nullptr : &active_;
  const smoothing::Settings limits = smoothing_settings();
  const hydro::GradHSettings settings{.eta = hydro::support_factor(limits.target_neighbours),
                                      .h_min = limits.h_min,
                                      .h_max = limits.h_max};
  search_radius_ = gas_.smoothing_length;
  for (const std::uint32_t i : active_.indices()) {
    search_radius_[i] *= 1 + grad_h_search_skin;
    if (limits.h_max > 0) search_radius_[i] = std::min(search_radius_[i], limits.h_max);
  }
  beyond_list_.assign(gas_.size(), 0);
  const ActiveSet* solving = active;
  for (int search = 1;; ++search) {
    find_neighbours(search_radius_);
    const hydro::SolveOutcome outcome = hydro::solve_density_grad_h(
        config_.hydro.kernels.density, gas_, neighbours_, {search_radius_, beyond_list_},
        settings, solving, config_.domain);
    phases_.lap(Phase::density);
    if (outcome.beyond_list == 0 || search >= searches) break;
    retry_.select(gas_.size(), [&](std::size_t i) { return beyond_list_[i] != 0; });
    solving = retry_.is_all() ? nullptr : &retry_;
  }
}

int Simulation::initialise(bool internal_energy_from_eos, int max_relaxation_sweeps) {
  active_.select_all(gas_.size());
  int sweeps = 0;
  const smoothing::Settings smoothing_limits = smoothing_settings();
  if (config_.domain.periodic) {
    wrap_positions();
    // No support beyond half the box's shortest side (Domain::max_support).
    for (double& h : gas_.smoothing_length) h = std::min(h, smoothing_limits.h_max);
  }
  if (hydro_on() && grad_h()) {
    // h follows from the density, solved to its tolerance from whatever h the particles start
    // with: no relaxation sweeps.
    update_tree(true);
    solve_smoothing_lengths(grad_h_initial_searches);
    ++sweeps;
    if (internal_energy_from_eos)
      for (std::size_t i = 0; i < gas_.size(); ++i)
        gas_.internal_energy[i] =
            eos::initial_internal_energy(config_.eos, gas_.density[i], gas_.internal_energy[i]);
  } else if (hydro_on()) {
    // Figure 11: from any starting h, eq. (49) reaches the target neighbour number in a few
    // sweeps. Counts are integers, so single particles keep stepping between neighbouring
    // counts (a change of ~0.3% for one neighbour at N = 57), and on a lattice, whose
    // neighbours come in shells, some never settle; converged means the mean change of h per
    // sweep is below 0.3%.
    while (sweeps < max_relaxation_sweeps) {
      update_tree(true);
      find_neighbours();
      hydro::compute_density(config_.hydro.kernels.density, gas_, neighbours_, nullptr,
                             config_.domain);
      ++sweeps;
      if (smoothing::adapt_smoothing_lengths(gas_, smoothing_limits).mean < 3e-3) break;
    }
    if (internal_energy_from_eos) {
      update_tree(true);
      find_neighbours();
      hydro::compute_density(config_.hydro.kernels.density, gas_, neighbours_, nullptr,
                             config_.domain);
      for (std::size_t i = 0; i < gas_.size(); ++i)
        gas_.internal_energy[i] =
            eos::initial_internal_energy(config_.eos, gas_.density[i], gas_.internal_energy[i]);
    }
  }
  if (switch_on()) hydro::start_viscosity_switch(gas_, config_.hydro.viscosity_switch);
  update_tree(true);
  compute_forces(false);
  if (switch_on()) hydro::remember_divergence(gas_);
  if (leapfrog())
    assign_steps();
  else
    update_limits();
  return sweeps;
}

// Forces for the active particles at the current positions: hydro (with the inactive neighbours'
// predicted state), self-gravity and the point masses. The point masses' accelerations are
// complete (they feel all the gas); the potential energy only when every particle is active.
void Simulation::compute_forces(bool adapt_smoothing) {
  const ActiveSet* active = active_.is_all() ? nullptr : &active_;
  const auto indices = active_.indices();
  if (hydro_on()) {
    if (grad_h()) {  // h, rho and Omega together, the lists with them
      phases_.lap(Phase::smoothing);
      solve_smoothing_lengths(grad_h_step_searches);
      if (active) refresh_inactive_neighbours();
      phases_.lap(Phase::eos);
    } else {
      if (adapt_smoothing) smoothing::adapt_smoothing_lengths(gas_, smoothing_settings(), active);
      phases_.lap(Phase::smoothing);
      find_neighbours();
      if (active) refresh_inactive_neighbours();
      phases_.lap(Phase::eos);
      hydro::compute_density(config_.hydro.kernels.density, gas_, neighbours_, active,
                             config_.domain);
      phases_.lap(Phase::density);
    }
    eos::evaluate(config_.eos, gas_.density, gas_.internal_energy, gas_.pressure, gas_.sound_speed,
                  indices);
    phases_.lap(Phase::eos);
    if (config_.hydro.viscosity.reconstruct_velocity)
      hydro::compute_velocity_gradient(config_.hydro.kernels.gradient, gas_, neighbours_, active,
                                       config_.domain);
    hydro::compute_hydro_forces(config_.hydro.kernels.gradient, gas_, neighbours_, viscosity(),
                                active, config_.domain, config_.hydro.formulation);
    phases_.lap(Phase::hydro_forces);
  } else {
    for (const std::uint32_t i : indices) {
      gas_.acceleration[i] = Vec3::Zero();
      gas_.internal_energy_rate[i] = 0;
    }
  }
  for (const std::uint32_t i : indices) gas_.potential[i] = 0;
  for (auto& point : points_) point.acceleration = Vec3::Zero();

  const GravityConfig& gravity = config_.gravity;
  if (gravity.enabled) {
    gravity::self_gravity(gravity.method, tree_, gas_.position, gas_.mass, gravity.softening,
                          gravity.G, gas_.acceleration, gas_.potential, gravity_workspace_, active);
    double self_energy = 0;  // (1/2) sum m phi: each pair once
    if (!active)
      for (std::size_t i = 0; i < gas_.size(); ++i)
        self_energy += 0.5 * gas_.mass[i] * gas_.potential[i];
    const double pair_energy =
        gravity::point_mass_gravity(gas_, points_, gravity.softening, gravity.G, active);
    if (!active) {
      double total = 0;  // gas potentials now include the point masses: count those pairs once
      for (std::size_t i = 0; i < gas_.size(); ++i) total += gas_.mass[i] * gas_.potential[i];
      potential_energy_ = total - self_energy + pair_energy;
    }
  }
  phases_.lap(Phase::gravity);

  if (config_.damping_time > 0) {
    const double rate = 1.0 / config_.damping_time;
    for (const std::uint32_t i : indices) gas_.acceleration[i] -= rate * gas_.velocity[i];
  }
}

// The inactive particles in an active particle's sums contribute their predicted density and
// internal energy (integrators/leapfrog.hpp): their pressure and sound speed follow from those.
void Simulation::refresh_inactive_neighbours() {
  flags_.assign(gas_.size(), 0);
  listed_.clear();
  for (const std::uint32_t i : active_.indices())
    for (const std::uint32_t j : neighbours_.of(i))
      if (!active_.contains(j) && !flags_[j]) {
        flags_[j] = 1;
        listed_.push_back(j);
      }
  eos::evaluate(config_.eos, gas_.density, gas_.internal_energy, gas_.pressure, gas_.sound_speed,
                listed_);
}

void Simulation::update_limits() {
  limits_ = timestep::global_limits(gas_, viscosity(), config_.hydro.enabled, softening(),
                                    config_.timestep);
  update_point_step();
}

// The point masses' smallest step: each one's eq. (58) with its softening, and their orbits about
// each other (which alone set the step of a scene of planets and moons without gas).
void Simulation::update_point_step() {
  point_step_ = std::numeric_limits<double>::infinity();
  for (const auto& point : points_)
    point_step_ =
        std::min(point_step_, timestep::point_mass_step(point, softening(), config_.timestep));
  if (config_.gravity.enabled)
    point_step_ = std::min(point_step_,
                           timestep::point_orbit_step(points_, config_.gravity.G, config_.timestep));
}

double Simulation::allowed_dt() const {
  const auto& settings = config_.timestep;
  if (settings.fixed_dt > 0 && !block_steps()) return settings.fixed_dt;
  double dt = leapfrog() ? smallest_step() : std::min(limits_.smallest(), point_step_);
  if (block_steps() && gas_.size() > 0) {
    // The cycle (the longest bin) is the smallest step times the least power of two that
    // reaches the longest step: the finest bin then steps at exactly the smallest step, as a
    // global step would, instead of up to half of it (bins of a cycle fixed in advance round
    // every step down by up to 2x, thesis §7.2.4). max_dt, when given, caps it (the thesis's
    // user-defined largest step).
    const auto [shortest, longest] = std::minmax_element(gas_.time_step.begin(), gas_.time_step.end());
    const double smallest = std::min(*shortest, point_step_);
    dt = *longest;
    if (smallest > 0 && std::isfinite(smallest) && std::isfinite(*longest))
      dt = std::ldexp(smallest, std::min(static_cast<int>(std::ceil(std::log2(*longest / smallest))),
                                         timestep::max_depth));
  }
  if (settings.max_dt > 0) dt = std::min(dt, settings.max_dt);
  // Beeman's variable-step predictor (eq. 60 generalised) scales the change in acceleration by
  // dt / dt_previous, so a long step after a short one (one that landed on an output time)
  // amplifies the noise in a - a_old by their ratio; growth of at most 2x per step keeps the
  // predictor within its second-order error.
  if (!leapfrog() && dt_previous_ > 0) dt = std::min(dt, 2 * dt_previous_);
  return dt;
}

double Simulation::smallest_step() const {
  if (!leapfrog()) return allowed_dt();
  double dt = point_step_;
  for (const double step : gas_.time_step) dt = std::min(dt, step);
  return dt;
}

timestep::StepLimits Simulation::step_limits(std::size_t i) const {
  return timestep::particle_step_limits(gas_, i, viscosity(), hydro_on(), softening(),
                                        config_.timestep);
}

int Simulation::occupied_bins() const {
  std::vector<char> occupied(timestep::max_depth + 1, 0);
  for (const std::uint8_t bin : gas_.time_bin) occupied[bin] = 1;
  return static_cast<int>(std::count(occupied.begin(), occupied.end(), 1));
}

std::vector<std::size_t> Simulation::step_histogram() const {
  std::vector<std::size_t> counts;
  for (const double dt : gas_.time_step) {
    const auto bin = static_cast<std::size_t>(
        std::min(timestep::bin_for_step(dt, cycle_length_), timestep::max_depth));
    if (bin >= counts.size()) counts.resize(bin + 1, 0);
    ++counts[bin];
  }
  return counts;
}

double Simulation::step(double dt_cap) {
  const double dt = leapfrog() ? step_leapfrog(dt_cap) : step_beeman(dt_cap);
  dt_previous_ = dt;
  ++steps_;
  return dt;
}

double Simulation::step_beeman(double dt_cap) {
  phases_.start();
  const double dt = std::min(allowed_dt(), dt_cap);
  integrators::beeman_predict(gas_, points_, dt, dt_previous_);
  wrap_positions();
  time_ += dt;
  phases_.lap(Phase::integration);
  update_tree(true);
  active_.select_all(gas_.size());
  compute_forces(true);
  integrators::beeman_correct(gas_, points_, dt);
  if (switch_on())
    for (std::size_t i = 0; i < gas_.size(); ++i)
      hydro::evolve_viscosity_alpha(gas_, i, dt, config_.hydro.viscosity_switch);
  last_active_ = gas_.size();
  phases_.lap(Phase::integration);
  form_sinks_and_accrete();
  phases_.lap(Phase::sinks);
  update_limits();
  phases_.lap(Phase::integration);
  return dt;
}

// One sub-step (thesis §7.2.4, Figure 15): every particle drifts to the next tick at which some
// step ends; those particles get new forces, their closing kick and new steps.
double Simulation::step_leapfrog(double dt_cap) {
  phases_.start();
  if (!in_cycle_) begin_cycle(dt_cap);
  const Tick next = next_tick();
  const double dt = static_cast<double>(next - now_) * tick_seconds_;
  integrators::drift(gas_, now_, next, tick_seconds_);
  wrap_positions();
  integrators::drift_points(points_, dt);
  now_ = next;
  in_cycle_ = now_ < timestep::cycle_ticks;
  time_ = in_cycle_ ? cycle_start_ + static_cast<double>(now_) * tick_seconds_
                    : cycle_start_ + cycle_length_;

  const bool everyone_active =
      std::all_of(gas_.step_end.begin(), gas_.step_end.end(), [&](Tick end) { return end == now_; });
  phases_.lap(Phase::integration);
  update_tree(everyone_active);
  if (everyone_active)
    active_.select_all(gas_.size());
  else
    active_.select(gas_.size(), [&](std::size_t i) { return gas_.step_end[i] == now_; });
  for (const std::uint32_t i : active_.indices()) {
    gas_.previous_acceleration[i] = gas_.acceleration[i];
    gas_.previous_internal_energy_rate[i] = gas_.internal_energy_rate[i];
  }
  for (auto& point : points_) point.previous_acceleration = point.acceleration;
  phases_.lap(Phase::integration);
  compute_forces(true);
  integrators::close_kicks(gas_, active_, now_, tick_seconds_);
  if (switch_on())  // over each active particle's own step, which ends now
    for (const std::uint32_t i : active_.indices())
      hydro::evolve_viscosity_alpha(
          gas_, i, static_cast<double>(now_ - gas_.step_begin[i]) * tick_seconds_,
          config_.hydro.viscosity_switch);
  integrators::close_point_kicks(points_, dt);
  last_active_ = active_.size();
  assign_steps();
  phases_.lap(Phase::integration);
  form_sinks_and_accrete();
  phases_.lap(Phase::sinks);
  return dt;
}

void Simulation::begin_cycle(double dt_cap) {
  cycle_length_ = std::min(allowed_dt(), dt_cap);
  cycle_start_ = time_;
  tick_seconds_ = cycle_length_ / static_cast<double>(timestep::cycle_ticks);
  now_ = 0;
  in_cycle_ = true;
  const bool block = block_steps();
  auto bin_of = [&](double dt) {
    return block ? std::min(timestep::bin_for_step(dt, cycle_length_), timestep::max_depth) : 0;
  };
  for (std::size_t i = 0; i < gas_.size(); ++i) {
    gas_.time_bin[i] = static_cast<std::uint8_t>(bin_of(gas_.time_step[i]));
    gas_.step_begin[i] = 0;
    gas_.step_end[i] = timestep::bin_ticks(gas_.time_bin[i]);
  }
  point_bin_ = bin_of(point_step_);
}

Tick Simulation::next_tick() const {
  // The point masses are kicked at every sub-step, and at least on their own bin's boundaries.
  const Tick point_step = timestep::bin_ticks(point_bin_);
  Tick next = points_.empty() ? timestep::cycle_ticks : (now_ / point_step + 1) * point_step;
  for (const Tick end : gas_.step_end) next = std::min(next, end);
  return next;
}

// The active particles' own steps (eq. 56, 58, 59), Saitoh & Makino's limiter with block steps,
// and, inside a cycle, their new bins and the waking of neighbours with too long steps. At the
// end of a cycle the bins wait for the next cycle's length (begin_cycle).
void Simulation::assign_steps() {
  timestep::particle_steps(gas_, active_, viscosity(), hydro_on(), softening(), config_.timestep);
  update_point_step();
  if (!block_steps()) return;
  const bool limiter = config_.timestep.timestep_limiter && hydro_on();
  if (limiter) {
    neighbour_steps_.resize(gas_.size());
    for (std::size_t j = 0; j < gas_.size(); ++j)
      neighbour_steps_[j] =
          static_cast<double>(gas_.step_end[j] - gas_.step_begin[j]) * tick_seconds_;
    timestep::limit_by_neighbours(gas_.time_step, neighbour_steps_, active_, neighbours_);
  }
  if (!in_cycle_) return;
  assign_bins();
  if (!limiter) return;
  for (const timestep::Wake& wake :
       timestep::find_wakes(gas_.step_begin, gas_.step_end, active_, neighbours_)) {
    integrators::shorten_step(gas_, wake.particle, wake.new_end, now_, tick_seconds_);
    wrap_into(config_.domain, std::span<Vec3>(&gas_.position[wake.particle], 1));
    // It now ends on the grid of the bin whose step is new_end - now.
    gas_.time_bin[wake.particle] = static_cast<std::uint8_t>(
        timestep::max_depth - std::countr_zero(static_cast<std::uint64_t>(wake.new_end - now_)));
  }
}

// Inside a cycle: each active particle's largest power-of-two bin not above its step, moved up
// only where its new step starts on that bin's boundary.
void Simulation::assign_bins() {
  for (const std::uint32_t i : active_.indices()) {
    const int wanted =
        std::min(timestep::bin_for_step(gas_.time_step[i], cycle_length_), timestep::max_depth);
    const int bin = timestep::aligned_bin(wanted, now_);
    gas_.time_bin[i] = static_cast<std::uint8_t>(bin);
    gas_.step_begin[i] = now_;
    gas_.step_end[i] = now_ + timestep::bin_ticks(bin);
  }
  point_bin_ = std::min(timestep::bin_for_step(point_step_, cycle_length_), timestep::max_depth);
}

// New sinks from the active gas (thesis §7.3), then accretion of active gas onto the points;
// what they absorbed leaves the gas.
void Simulation::form_sinks_and_accrete() {
  if (!config_.gravity.enabled) return;
  const double eps = config_.gravity.softening, G = config_.gravity.G;
  flags_.assign(gas_.size(), 0);
  const std::vector<PointMass> points_before = points_;
  sinks::AccretionResult result;
  if (config_.sinks.enabled && hydro_on())
    result += sinks::form_sinks(gas_, points_, neighbours_, active_, config_.sinks, eps, G, flags_);
  result += sinks::accrete(gas_, points_, eps, G, active_.is_all() ? nullptr : &active_,
                           config_.sinks.angular_momentum_check, flags_);
  if (result.absorbed > 0) {
    check_accretion_balance(points_before);
    gas_.remove_if(flags_);
  }
  accreted_energy_ += result.energy_removed;
  accreted_particles_ += result.absorbed;
  sinks_formed_ += result.sinks_formed;
}

// Mass and momentum of the points before a merge plus the gas they took, against the points
// after it (new sinks included), while the absorbed gas is still flagged in flags_.
void Simulation::check_accretion_balance(const std::vector<PointMass>& points_before) {
  double mass_before = 0, mass_after = 0, total_mass = 0, momentum_scale = 0;
  Vec3 momentum_before = Vec3::Zero(), momentum_after = Vec3::Zero();
  for (const PointMass& p : points_before) {
    mass_before += p.mass;
    momentum_before += p.mass * p.velocity;
  }
  for (const PointMass& p : points_) {
    mass_after += p.mass;
    momentum_after += p.mass * p.velocity;
    total_mass += p.mass;
    momentum_scale += p.mass * p.velocity.norm();
  }
  for (std::size_t i = 0; i < gas_.size(); ++i) {
    if (flags_[i]) {
      mass_before += gas_.mass[i];
      momentum_before += gas_.mass[i] * gas_.velocity[i];
    } else {
      total_mass += gas_.mass[i];
      momentum_scale += gas_.mass[i] * gas_.velocity[i].norm();
    }
  }
  accretion_balance_.mass =
      std::max(accretion_balance_.mass, std::abs(mass_after - mass_before) / total_mass);
  accretion_balance_.momentum =
      std::max(accretion_balance_.momentum,
               (momentum_after - momentum_before).norm() / std::max(momentum_scale, 1e-300));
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
    d.mass += m;
    d.mass_moment += m * gas_.position[i].squaredNorm();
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
    d.mass += point.mass;
    d.mass_moment += point.mass * point.position.squaredNorm();
    d.momentum += point.mass * point.velocity;
    d.angular_momentum += point.mass * point.position.cross(point.velocity) + point.spin;
  }
  if (gas_.size() > 0)
    d.mean_neighbours = neighbours / static_cast<double>(gas_.size());
  else
    d.min_smoothing_length = 0;
  return d;
}

}  // namespace sphlab
