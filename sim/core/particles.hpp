#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "sim/core/vec.hpp"

namespace sphlab {

// SPH gas particles, one array per field (structure of arrays). All quantities in SI units.
// The tree reorders every array along a space-filling curve; `id` keeps each particle's identity.
struct Particles {
  // State integrated in time.
  std::vector<Vec3> position;
  std::vector<Vec3> velocity;
  std::vector<double> internal_energy;  // specific, J/kg (thesis §4.2: epsilon)
  std::vector<double> mass;
  std::vector<double> smoothing_length;  // kernel support radius h (thesis eq. 22)
  // The viscosity's alpha_i under a switch (hydro/viscosity_switch.hpp), integrated with the
  // step; zeros and unread without one.
  std::vector<double> viscosity_alpha;

  // Rates: current and previous step (Beeman, thesis eq. 60, needs a(t - dt)).
  std::vector<Vec3> acceleration;
  std::vector<Vec3> previous_acceleration;
  std::vector<double> internal_energy_rate;
  std::vector<double> previous_internal_energy_rate;
  // Beeman's corrector (eq. 60) needs a(t - dt) after a(t + dt) is known; the predictor leaves
  // the part of the correction that uses the old rates here, so no third rate array is kept.
  std::vector<Vec3> velocity_correction;
  std::vector<double> energy_correction;

  // Derived each step from the neighbours.
  std::vector<double> density;
  std::vector<double> pressure;
  std::vector<double> sound_speed;
  std::vector<double> velocity_divergence;  // thesis eq. (57)
  // div v at the start of the particle's step, for Cullen & Dehnen's switch
  // (hydro/viscosity_switch.hpp); unread by the others.
  std::vector<double> previous_velocity_divergence;
  std::vector<double> max_mu;               // max_j |mu_ij|, for the CFL condition (eq. 55-56)
  std::vector<double> potential;            // gravitational potential per unit mass, J/kg
  std::vector<std::uint32_t> neighbour_count;  // j != i with r_ij <= h_i (eq. 49's N_i)
  std::vector<double> omega;  // the grad-h formulation's Omega_i (hydro/grad_h.hpp); else unused
  // (grad v)_i, linearly exact (hydro/velocity_gradient.hpp), for the viscosity's velocity
  // reconstruction. Optional (is_optional_field): empty unless the reconstruction is on.
  std::vector<Mat3> velocity_gradient;

  // Time stepping (thesis §7.2). `time_step` is the step the particle's own limiters allow
  // (eq. 56, 58, 59, and the neighbour limiter with block steps). With block steps
  // (timestep/time_bins.hpp) the particle's current step runs from tick `step_begin` to tick
  // `step_end` of the cycle, in bin `time_bin`.
  std::vector<double> time_step;  // s
  std::vector<std::int64_t> step_begin;
  std::vector<std::int64_t> step_end;
  std::vector<std::uint8_t> time_bin;

  std::vector<std::uint32_t> id;
  std::vector<std::uint16_t> body;

  std::size_t size() const { return position.size(); }
  void resize(std::size_t n);
  // Reorders every field so that new index k holds what was at order[k].
  void permute(std::span<const std::uint32_t> order);
  // The same through `scratch`'s arrays, which a caller that permutes every step keeps: each
  // field is written into the scratch array of its type and the two swapped, so after the first
  // call nothing is allocated (a fresh array per field per step cost more in page faults, on
  // one core, than the copying itself).
  struct PermuteScratch;
  void permute(std::span<const std::uint32_t> order, PermuteScratch& scratch);
  // Appends `other` (its ids are renumbered to follow ours).
  void append(const Particles& other);
  // Removes the particles whose flag is set, keeping the order of the rest.
  void remove_if(const std::vector<char>& flag);
};

// Every per-particle array of Particles, once: resizing, permuting, appending, removing and
// checkpoints go through this list, so a field added to Particles and here is handled by all.
inline constexpr auto particle_fields = std::make_tuple(
    &Particles::position, &Particles::velocity, &Particles::internal_energy, &Particles::mass,
    &Particles::smoothing_length, &Particles::viscosity_alpha, &Particles::acceleration,
    &Particles::previous_acceleration, &Particles::internal_energy_rate,
    &Particles::previous_internal_energy_rate, &Particles::velocity_correction,
    &Particles::energy_correction, &Particles::density, &Particles::pressure,
    &Particles::sound_speed, &Particles::velocity_divergence,
    &Particles::previous_velocity_divergence, &Particles::max_mu, &Particles::potential,
    &Particles::neighbour_count, &Particles::omega, &Particles::velocity_gradient,
    &Particles::time_step, &Particles::step_begin, &Particles::step_end, &Particles::time_bin,
    &Particles::id, &Particles::body);

// A field that only some runs use and only they allocate: it is empty (absent) or holds one
// element per particle, and resizing, permuting, appending and removing keep it so.
template <class Member>
constexpr bool is_optional_field(Member member) {
  if constexpr (std::is_same_v<Member, decltype(&Particles::velocity_gradient)>)
    return member == &Particles::velocity_gradient;
  else
    return false;
}

struct Particles::PermuteScratch {
  std::tuple<std::vector<Vec3>, std::vector<Mat3>, std::vector<double>, std::vector<std::uint32_t>,
             std::vector<std::int64_t>, std::vector<std::uint8_t>, std::vector<std::uint16_t>>
      arrays;
};

// A gravitating point: a planet, or a sink. It feels and exerts gravity, no pressure, and may
// absorb gas that reaches its accretion radius (sinks/accretion.hpp): a planet everything that
// touches it, a sink only gas bound to it.
struct PointMass {
  std::string name;
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 acceleration = Vec3::Zero();
  Vec3 previous_acceleration = Vec3::Zero();
  Vec3 velocity_correction = Vec3::Zero();
  double mass = 0;
  double radius = 0;            // physical radius, for drawing
  double softening = 0;         // Plummer softening of its gravity, m
  double accretion_radius = 0;  // gas inside it is absorbed; 0: none
  Vec3 spin = Vec3::Zero();     // angular momentum absorbed about its own centre, kg m^2/s
  bool fixed = false;           // true: an external potential that does not move
  bool sink = false;            // formed from collapsing gas (thesis §7.3); accretes bound gas only
  std::uint16_t body = 0;
};

}  // namespace sphlab
