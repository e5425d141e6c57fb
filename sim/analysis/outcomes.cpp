#include "sim/analysis/outcomes.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "sim/analytic/roche.hpp"

namespace sphlab::analysis {

namespace {

// Plummer-softened potential at `x` of the masses `source` (skipping index `self` of them):
// phi = -G sum_j m_j / sqrt(r^2 + eps^2).
double potential_at(const Vec3& x, const std::vector<Vec3>& source_position,
                    const std::vector<double>& source_mass, std::size_t self, double eps2,
                    double G) {
  double sum = 0;
  for (std::size_t j = 0; j < source_position.size(); ++j) {
    if (j == self) continue;
    sum += source_mass[j] / std::sqrt((source_position[j] - x).squaredNorm() + eps2);
  }
  return -G * sum;
}

// The self-bound set of `body`'s gas by iterative unbinding (see bound_mass in the header).
struct BoundSet {
  std::vector<std::size_t> members;
  double mass = 0;
  int iterations = 0;
  Vec3 centre = Vec3::Zero();
  Vec3 centre_velocity = Vec3::Zero();
};

BoundSet bound_set(const State& state, std::uint16_t body) {
  std::vector<std::size_t> members;
  for (std::size_t i = 0; i < state.position.size(); ++i)
    if (state.body[i] == body) members.push_back(i);
  const double eps2 = state.softening * state.softening;
  BoundSet result;
  // Passes until no particle leaves; each pass removes at least one particle or stops, so at
  // most members.size() passes, and in practice a handful.
  while (!members.empty()) {
    ++result.iterations;
    std::vector<Vec3> x(members.size());
    std::vector<double> m(members.size());
    Vec3 momentum = Vec3::Zero();
    double total = 0;
    for (std::size_t k = 0; k < members.size(); ++k) {
      x[k] = state.position[members[k]];
      m[k] = state.mass[members[k]];
      momentum += m[k] * state.velocity[members[k]];
      total += m[k];
    }
    const Vec3 v_cm = momentum / total;
    std::vector<char> keep(members.size(), 0);
#pragma omp parallel for schedule(dynamic, 64)
    for (std::size_t k = 0; k < members.size(); ++k) {
      const double kinetic = 0.5 * (state.velocity[members[k]] - v_cm).squaredNorm();
      keep[k] = kinetic + potential_at(x[k], x, m, k, eps2, state.G) < 0;
    }
    std::vector<std::size_t> bound;
    for (std::size_t k = 0; k < members.size(); ++k)
      if (keep[k]) bound.push_back(members[k]);
    const bool converged = bound.size() == members.size();
    members = std::move(bound);
    if (converged) {
      result.mass = total;
      result.centre_velocity = v_cm;
      for (std::size_t k = 0; k < x.size(); ++k) result.centre += m[k] * x[k];
      result.centre /= total;
      break;
    }
  }
  result.members = std::move(members);
  return result;
}

}  // namespace

BoundMass summary_of(const BoundSet& set) {
  return {.mass = set.mass,
          .particles = set.members.size(),
          .iterations = set.iterations,
          .centre = set.centre,
          .centre_velocity = set.centre_velocity};
}

BoundMass bound_mass(const State& state, std::uint16_t body) {
  return summary_of(bound_set(state, body));
}

Planet planet_of(const State& state, std::uint16_t body) {
  const BoundSet set = bound_set(state, body);
  Planet planet;
  planet.bound = summary_of(set);
  std::vector<std::pair<double, double>> distance_and_mass;
  distance_and_mass.reserve(set.members.size());
  for (std::size_t i : set.members)
    distance_and_mass.emplace_back((state.position[i] - set.centre).norm(), state.mass[i]);
  std::sort(distance_and_mass.begin(), distance_and_mass.end());
  double enclosed = 0;
  for (const auto& [distance, mass] : distance_and_mass) {
    enclosed += mass;
    planet.radius = distance;
    if (enclosed >= 0.95 * set.mass) break;
  }
  return planet;
}

bool merged_into(const BoundMass& remnant, const Planet& planet) {
  return remnant.particles > 0 && planet.bound.particles > 0 &&
         (remnant.centre - planet.bound.centre).norm() < planet.radius;
}

OrbitingMass orbiting_mass(const State& state, std::uint16_t planet_body) {
  return orbiting_mass(state, planet_of(state, planet_body));
}

OrbitingMass orbiting_mass(const State& state, const Planet& p) {
  const BoundMass& planet = p.bound;
  OrbitingMass result;
  if (planet.particles == 0) return result;
  const Vec3& centre = planet.centre;
  result.planet_radius = p.radius;
  result.planet_mass = planet.mass;
  result.roche_limit =
      analytic::roche_coefficient(analytic::RocheSatellite::fluid) * result.planet_radius;
  const double eps2 = state.softening * state.softening;
  for (std::size_t i = 0; i < state.position.size(); ++i) {
    const double r2 = (state.position[i] - centre).squaredNorm();
    if (r2 <= result.roche_limit * result.roche_limit) continue;
    const double energy = 0.5 * (state.velocity[i] - planet.centre_velocity).squaredNorm() -
                          state.G * planet.mass / std::sqrt(r2 + eps2);
    if (energy < 0) {
      result.mass += state.mass[i];
      ++result.particles;
    }
  }
  return result;
}

double escaping_mass(const State& state) {
  std::vector<Vec3> x = state.position;
  std::vector<double> m = state.mass;
  x.insert(x.end(), state.point_position.begin(), state.point_position.end());
  m.insert(m.end(), state.point_mass.begin(), state.point_mass.end());
  Vec3 momentum = Vec3::Zero();
  double total = 0;
  for (std::size_t i = 0; i < state.position.size(); ++i) {
    momentum += state.mass[i] * state.velocity[i];
    total += state.mass[i];
  }
  for (std::size_t p = 0; p < state.point_position.size(); ++p) {
    momentum += state.point_mass[p] * state.point_velocity[p];
    total += state.point_mass[p];
  }
  if (!(total > 0)) return 0;
  const Vec3 v_cm = momentum / total;
  const double eps2 = state.softening * state.softening;
  // Each particle's verdict on the threads, the masses added in particle order, so that the
  // outcome does not depend on which thread finished first.
  std::vector<char> unbound(state.position.size(), 0);
#pragma omp parallel for schedule(dynamic, 64)
  for (std::size_t i = 0; i < state.position.size(); ++i) {
    const double kinetic = 0.5 * (state.velocity[i] - v_cm).squaredNorm();
    unbound[i] = kinetic + potential_at(x[i], x, m, i, eps2, state.G) > 0;
  }
  double escaping = 0;
  for (std::size_t i = 0; i < unbound.size(); ++i)
    if (unbound[i]) escaping += state.mass[i];
  return escaping;
}

SinkMass sink_mass(const State& state) {
  SinkMass result;
  for (std::size_t p = 0; p < state.point_mass.size(); ++p)
    if (state.point_is_sink[p]) {
      result.mass += state.point_mass[p];
      ++result.count;
    }
  return result;
}

double central_density(const State& state, std::optional<std::uint16_t> body) {
  double highest = 0;
  for (std::size_t i = 0; i < state.density.size(); ++i)
    if (!body || state.body[i] == *body) highest = std::max(highest, state.density[i]);
  return highest;
}

}  // namespace sphlab::analysis
