#include "sim/sinks/formation.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "sim/gravity/softening.hpp"

namespace sphlab::sinks {

namespace {

bool inside_a_point(const Vec3& x, const std::vector<PointMass>& points) {
  return std::any_of(points.begin(), points.end(), [&](const PointMass& p) {
    return p.accretion_radius > 0 &&
           (x - p.position).squaredNorm() < p.accretion_radius * p.accretion_radius;
  });
}

bool at_potential_minimum(const Particles& gas, std::size_t i,
                          const tree::NeighbourLists& neighbours,
                          const std::vector<char>& absorbed) {
  for (const std::uint32_t j : neighbours.of(i))
    if (!absorbed[j] && gas.potential[j] < gas.potential[i]) return false;
  return true;
}

// E_kin about the group's centre-of-mass motion + E_thermal + the group's own softened E_pot.
// The thermal support is that of a monatomic gas at each particle's pressure, (3/2) P / rho
// (Bate et al.'s alpha = E_thermal / |E_grav| counts (3/2) N k T): equal to u for the ideal gas
// with gamma = 5/3, while with a barotropic EOS u is only the bookkeeping of compression work,
// radiated away in the isothermal phase, and would overstate it many times in a deep collapse.
double group_energy(const Particles& gas, const std::vector<std::size_t>& group, double softening,
                    double G) {
  double mass = 0, energy = 0;
  Vec3 momentum = Vec3::Zero();
  for (const std::size_t i : group) {
    mass += gas.mass[i];
    momentum += gas.mass[i] * gas.velocity[i];
  }
  const Vec3 drift = momentum / mass;
  for (std::size_t x = 0; x < group.size(); ++x) {
    const std::size_t i = group[x];
    energy += 0.5 * gas.mass[i] * (gas.velocity[i] - drift).squaredNorm() +
              gas.mass[i] * 1.5 * gas.pressure[i] / gas.density[i];
    for (std::size_t y = x + 1; y < group.size(); ++y) {
      const std::size_t j = group[y];
      energy -=
          G * gas.mass[i] * gas.mass[j] *
          gravity::plummer((gas.position[i] - gas.position[j]).squaredNorm(), softening * softening)
              .inverse_distance;
    }
  }
  return energy;
}

}  // namespace

AccretionResult form_sinks(Particles& gas, std::vector<PointMass>& points,
                           const tree::NeighbourLists& neighbours, const ActiveSet& candidates,
                           const SinkSettings& settings, double softening, double G,
                           std::vector<char>& absorbed) {
  AccretionResult result;
  std::vector<std::size_t> dense;
  for (const std::uint32_t i : candidates.indices())
    if (gas.density[i] > settings.density_threshold) dense.push_back(i);
  std::sort(dense.begin(), dense.end(), [&](std::size_t a, std::size_t b) {
    return gas.density[a] != gas.density[b] ? gas.density[a] > gas.density[b] : a < b;
  });
  const double r2 = settings.accretion_radius * settings.accretion_radius;
  std::vector<std::size_t> group;
  for (const std::size_t c : dense) {
    if (absorbed[c] || gas.velocity_divergence[c] >= 0 || inside_a_point(gas.position[c], points) ||
        !at_potential_minimum(gas, c, neighbours, absorbed))
      continue;
    group.clear();
    for (std::size_t j = 0; j < gas.size(); ++j)
      if (!absorbed[j] && (gas.position[j] - gas.position[c]).squaredNorm() < r2)
        group.push_back(j);
    if (group_energy(gas, group, softening, G) >= 0) continue;

    PointMass sink;
    sink.name = fmt::format(
        "sink {}",
        std::count_if(points.begin(), points.end(), [](const PointMass& p) { return p.sink; }) + 1);
    sink.position = gas.position[c];
    sink.radius = 0;  // a star's radius is far below the resolution: drawn as a point
    sink.accretion_radius = settings.accretion_radius;
    sink.softening = settings.softening;
    sink.sink = true;
    sink.body = gas.body[c];
    points.push_back(sink);
    result.energy_removed += absorb(gas, points, points.size() - 1, group, absorbed, softening, G);
    result.absorbed += group.size();
    ++result.sinks_formed;
  }
  return result;
}

}  // namespace sphlab::sinks
