#include "common/plummer.hpp"

#include <algorithm>
#include <cmath>

#include "common/constants.hpp"

namespace sphlab {

double plummer_density(double r, double scale_radius) {
  const double a = scale_radius;
  return 3.0 / (4.0 * constants::pi * a * a * a) * std::pow(1.0 + r * r / (a * a), -2.5);
}

double plummer_mass_within(double r, double scale_radius) {
  return r * r * r / std::pow(r * r + scale_radius * scale_radius, 1.5);
}

std::array<double, 3> random_direction(std::mt19937_64& random) {
  std::uniform_real_distribution<double> uniform(-1, 1);
  const double z = uniform(random);
  const double phi = constants::pi * uniform(random);
  const double s = std::sqrt(1 - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}

std::vector<std::array<double, 3>> plummer_positions(std::size_t n, std::uint64_t seed,
                                                     double scale_radius,
                                                     double max_mass_fraction) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> fraction(0.0, max_mass_fraction);
  std::vector<std::array<double, 3>> positions;
  positions.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    // M(r) = X  =>  r = a / sqrt(X^(-2/3) - 1); X floored so that X^(-2/3) stays finite.
    const double x = std::max(fraction(random), 1e-12);
    const double r = scale_radius / std::sqrt(std::pow(x, -2.0 / 3.0) - 1.0);
    const std::array<double, 3> direction = random_direction(random);
    positions.push_back({r * direction[0], r * direction[1], r * direction[2]});
  }
  return positions;
}

}  // namespace sphlab
