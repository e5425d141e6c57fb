#include "sim/ic/distributions.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "common/plummer.hpp"

namespace sphlab::ic {

namespace {

Vec3 random_unit_vector(std::mt19937_64& random) {
  const std::array<double, 3> d = random_direction(random);
  return {d[0], d[1], d[2]};
}

Particles empty(std::size_t n) {
  Particles p;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.mass[i] = 1.0 / static_cast<double>(n);
    p.id[i] = static_cast<std::uint32_t>(i);
  }
  return p;
}

}  // namespace

Particles plummer_sphere(std::size_t n, std::uint64_t seed, double scale_radius) {
  const auto positions = plummer_positions(n, seed, scale_radius, 0.999);
  Particles p = empty(n);
  for (std::size_t i = 0; i < n; ++i)
    p.position[i] = Vec3(positions[i][0], positions[i][1], positions[i][2]);
  return p;
}

Particles uniform_ball(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Particles p = empty(n);
  for (std::size_t i = 0; i < n; ++i) p.position[i] = std::cbrt(uniform(random)) * random_unit_vector(random);
  return p;
}

Particles impact_pair(std::size_t n, std::uint64_t seed) {
  const std::size_t small = n / 10;
  Particles target = plummer_sphere(n - small, seed);
  const Particles impactor = plummer_sphere(small, seed + 1, 1.0 / 3.0);
  Particles p = target;
  p.append(impactor);
  for (std::size_t i = 0; i < n; ++i) p.mass[i] = 1.0 / static_cast<double>(n);
  for (std::size_t i = n - small; i < n; ++i) p.position[i] += Vec3(2.0, 0.0, 0.0);
  return p;
}

Particles distribution(std::string_view name, std::size_t n, std::uint64_t seed) {
  if (name == "plummer") return plummer_sphere(n, seed);
  if (name == "uniform") return uniform_ball(n, seed);
  if (name == "impact") return impact_pair(n, seed);
  throw std::invalid_argument("unknown distribution \"" + std::string(name) +
                              "\" (expected plummer, uniform or impact)");
}

}  // namespace sphlab::ic
