#pragma once

// What a run came to, measured on one state (a sweep's members' final snapshots): the mass that
// stays bound to a body, the mass escaping the system, the mass in sinks and the central
// density. Plain arrays in, numbers out: this knows nothing of snapshots, scenes or the run, so
// that tests give it synthetic clumps with known answers.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "sim/core/vec.hpp"

namespace sphlab::analysis {

// One state in SI units, in any inertial frame.
struct State {
  // Gas particles.
  std::vector<Vec3> position, velocity;  // m, m/s
  std::vector<double> mass;              // kg
  std::vector<double> density;           // kg/m^3
  std::vector<std::uint16_t> body;       // scene body index of each
  // Point masses and sinks.
  std::vector<Vec3> point_position, point_velocity;
  std::vector<double> point_mass;
  std::vector<std::uint8_t> point_is_sink;
  double softening = 0;  // m: the Plummer softening of every pair, as the run's gravity
  double G = 6.67430e-11;
};

struct BoundMass {
  double mass = 0;  // kg of the self-bound set
  std::size_t particles = 0;
  int iterations = 0;                   // passes until no particle left the set
  Vec3 centre = Vec3::Zero();           // centre of mass of the bound set
  Vec3 centre_velocity = Vec3::Zero();  // of the bound set
};

// Iterative unbinding of the gas of `body`: starting from all its particles, a particle stays
// when its kinetic energy in the bound set's centre-of-mass frame plus its potential energy from
// the rest of the bound set (Plummer-softened, direct summation) is negative:
//   (1/2) m_i |v_i - v_cm|^2 - G m_i sum_{j in bound, j != i} m_j / sqrt(r_ij^2 + eps^2) < 0,
// and the set and its centre of mass are recomputed until no particle leaves. Internal energy is
// left out on purpose: in a fluid body it is pressure support, not motion that carries matter
// away, and counting it would call the hot, still-whole surface of a relaxed body unbound.
// Removal is one-way, as in SUBFIND and the giant-impact literature (Canup 2004).
BoundMass bound_mass(const State& state, std::uint16_t body);

// A body's self-bound set (bound_mass) and its size: the radius about its centre of mass that
// encloses 95 % of the set's mass, so that a thin disc or a few strays of its own material do
// not inflate it.
struct Planet {
  BoundMass bound;
  double radius = 0;  // m
};
Planet planet_of(const State& state, std::uint16_t body);

// Whether a body's self-bound set has merged into `planet`: its centre of mass lies within the
// planet's radius. Such a set is still self-bound (a merged impactor's matter moves with the
// planet and keeps together), but it is part of the planet, not a remnant of its own.
bool merged_into(const BoundMass& remnant, const Planet& planet);

// The gas in orbit about a planet beyond its fluid Roche limit: what can gather into a moon
// (the giant impact's orbiting clump and the outer disc, Canup 2004) rather than fall back or
// be torn apart. The planet is planet_of(`planet_body`) above, R_p its radius; the Roche limit is
// the fluid one of a satellite as dense as the planet, 2.44 R_p (sim/analytic/roche.hpp). Counted
// is every gas particle, of any body, farther than the limit from the planet's centre whose
// two-body energy with the planet is negative,
//   (1/2) |v - v_p|^2 - G M_p / sqrt(r^2 + eps^2) < 0.
// A merged impactor lies inside R_p and counts nothing; ejecta that escape count nothing.
struct OrbitingMass {
  double mass = 0;  // kg
  std::size_t particles = 0;
  double planet_mass = 0;    // kg
  double planet_radius = 0;  // m
  double roche_limit = 0;    // m
};
OrbitingMass orbiting_mass(const State& state, std::uint16_t planet_body);
// The same about a planet already measured (planet_of), so that it is not unbound twice.
OrbitingMass orbiting_mass(const State& state, const Planet& planet);

// Gas whose energy in the centre-of-mass frame of everything (gas and point masses) is positive,
// (1/2) m |v - v_cm|^2 + m phi(r) > 0, with phi from all the gas and point masses: the mass that
// leaves the system for good.
double escaping_mass(const State& state);

// Mass and number of the sinks (point masses formed from gas).
struct SinkMass {
  double mass = 0;
  std::size_t count = 0;
};
SinkMass sink_mass(const State& state);

// The central density: the largest SPH density of the gas (of `body`, if given): where a core
// forms, or a body's centre.
double central_density(const State& state, std::optional<std::uint16_t> body = std::nullopt);

}  // namespace sphlab::analysis
