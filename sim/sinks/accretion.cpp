#include "sim/sinks/accretion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/gravity/softening.hpp"

namespace sphlab::sinks {

namespace {

// Potential per unit mass at x from all gas not flagged and from the other point masses.
double potential_at(const Vec3& x, const Particles& gas, const std::vector<char>& skip,
                    const std::vector<PointMass>& points, std::size_t self, double softening,
                    double G) {
  double phi = 0;
  const double eps = std::max(softening, points[self].softening);
  for (std::size_t j = 0; j < gas.size(); ++j)
    if (!skip[j])
      phi -= G * gas.mass[j] *
             gravity::plummer((gas.position[j] - x).squaredNorm(), eps * eps).inverse_distance;
  for (std::size_t b = 0; b < points.size(); ++b) {
    if (b == self) continue;
    const double e = std::max(points[self].softening, points[b].softening);
    phi -= G * points[b].mass *
           gravity::plummer((points[b].position - x).squaredNorm(), e * e).inverse_distance;
  }
  return phi;
}

// Specific orbital energy of gas particle i about point p, or +infinity if the sink's tests
// refuse it.
double binding_energy(const Particles& gas, std::size_t i, const PointMass& p, double softening,
                      double G, bool angular_momentum_check) {
  const Vec3 r = gas.position[i] - p.position;
  const Vec3 v = gas.velocity[i] - p.velocity;
  const double eps = std::max(softening, p.softening);
  const double energy = 0.5 * v.squaredNorm() -
                        G * p.mass * gravity::plummer(r.squaredNorm(), eps * eps).inverse_distance;
  const bool spins_too_fast =
      angular_momentum_check && r.cross(v).squaredNorm() >= G * p.mass * p.accretion_radius;
  return energy < 0 && !spins_too_fast ? energy : std::numeric_limits<double>::infinity();
}

}  // namespace

double absorb(Particles& gas, std::vector<PointMass>& points, std::size_t index,
              std::span<const std::size_t> group, std::vector<char>& absorbed, double softening,
              double G) {
  PointMass& point = points[index];
  const double kinetic_before = 0.5 * point.mass * point.velocity.squaredNorm();
  const double phi_before =
      potential_at(point.position, gas, absorbed, points, index, softening, G);
  // E_before - E_after. The point's pairs with everything (absorbed gas included): M phi(X).
  double removed = point.mass * phi_before;
  double mass = point.mass;
  Vec3 moment = point.mass * point.position, momentum = point.mass * point.velocity;
  Vec3 force = point.mass * point.acceleration;
  Vec3 previous_force = point.mass * point.previous_acceleration;
  Vec3 correction = point.mass * point.velocity_correction;
  for (const std::size_t i : group) {
    const double m = gas.mass[i];
    removed +=
        0.5 * m * gas.velocity[i].squaredNorm() + m * gas.internal_energy[i] + m * gas.potential[i];
    mass += m;
    moment += m * gas.position[i];
    momentum += m * gas.velocity[i];
    force += m * gas.acceleration[i];
    previous_force += m * gas.previous_acceleration[i];
    correction += m * gas.velocity_correction[i];
    absorbed[i] = 1;
  }
  const Vec3 centre = moment / mass, velocity = momentum / mass;
  // Angular momentum about the new centre, in the frame of its motion, becomes spin.
  point.spin += point.mass * (point.position - centre).cross(point.velocity - velocity);
  for (const std::size_t i : group)
    point.spin += gas.mass[i] * (gas.position[i] - centre).cross(gas.velocity[i] - velocity);
  // The pairs between absorbed particles are counted twice in the sum of m phi: count once.
  for (std::size_t x = 0; x < group.size(); ++x)
    for (std::size_t y = x + 1; y < group.size(); ++y) {
      const std::size_t i = group[x], j = group[y];
      removed +=
          G * gas.mass[i] * gas.mass[j] *
          gravity::plummer((gas.position[i] - gas.position[j]).squaredNorm(), softening * softening)
              .inverse_distance;
    }
  // Each absorbed particle's pair with the point is in both its phi and the point's phi.
  const double eps = std::max(softening, point.softening);
  for (const std::size_t i : group)
    removed += G * gas.mass[i] * point.mass *
               gravity::plummer((gas.position[i] - point.position).squaredNorm(), eps * eps)
                   .inverse_distance;

  point.mass = mass;
  point.position = centre;
  point.velocity = velocity;
  point.acceleration = force / mass;
  point.previous_acceleration = previous_force / mass;
  point.velocity_correction = correction / mass;
  const double phi_after = potential_at(point.position, gas, absorbed, points, index, softening, G);
  removed +=
      kinetic_before - 0.5 * point.mass * point.velocity.squaredNorm() - point.mass * phi_after;
  return removed;
}

AccretionResult accrete(Particles& gas, std::vector<PointMass>& points, double softening, double G,
                        const ActiveSet* candidates, bool angular_momentum_check,
                        std::vector<char>& absorbed) {
  AccretionResult result;
  std::vector<std::vector<std::size_t>> groups(points.size());
  for (std::size_t k = 0; k < loop_count(candidates, gas.size()); ++k) {
    const std::size_t i = particle_at(candidates, k);
    if (absorbed[i]) continue;
    std::size_t taker = points.size();
    double most_bound = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < points.size(); ++a) {
      const PointMass& point = points[a];
      if (point.fixed || point.accretion_radius <= 0) continue;
      if ((gas.position[i] - point.position).squaredNorm() >=
          point.accretion_radius * point.accretion_radius)
        continue;
      if (!point.sink) {
        taker = a;  // a planet's surface takes it, before any sink
        break;
      }
      const double energy = binding_energy(gas, i, point, softening, G, angular_momentum_check);
      if (energy < most_bound) {
        most_bound = energy;
        taker = a;
      }
    }
    if (taker < points.size()) groups[taker].push_back(i);
  }
  for (std::size_t a = 0; a < points.size(); ++a) {
    if (groups[a].empty()) continue;
    result.energy_removed += absorb(gas, points, a, groups[a], absorbed, softening, G);
    result.absorbed += groups[a].size();
  }
  return result;
}

}  // namespace sphlab::sinks
