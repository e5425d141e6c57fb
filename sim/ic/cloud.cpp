#include "sim/ic/cloud.hpp"

#include <cmath>
#include <random>

#include "common/constants.hpp"
#include "sim/ic/sphere.hpp"

namespace sphlab::ic {

void add_turbulence(Particles& body, double rms_speed, double radius, std::uint64_t seed) {
  if (rms_speed <= 0 || body.size() == 0) return;
  std::mt19937_64 random(seed);
  std::normal_distribution<double> gaussian;
  std::uniform_real_distribution<double> uniform(0, 1);
  struct Mode {
    Vec3 k, amplitude;
    double phase;
  };
  std::vector<Mode> modes;
  const double k_min = constants::pi / radius;  // a wavelength of one diameter
  for (int m = 0; m < 64; ++m) {
    const double k = k_min * std::pow(10.0, uniform(random));  // up to ten times shorter
    const Vec3 direction = Vec3(gaussian(random), gaussian(random), gaussian(random)).normalized();
    const Vec3 e = Vec3(gaussian(random), gaussian(random), gaussian(random));
    // e x k is perpendicular to k: each wave, and so the sum, has zero divergence.
    modes.push_back({k * direction, e.cross(direction) / (k * k), 2 * constants::pi * uniform(random)});
  }
  const Vec3 centre = centre_of_mass(body);
  std::vector<Vec3> field(body.size(), Vec3::Zero());
  double mass = 0, sum2 = 0;
  Vec3 momentum = Vec3::Zero();
  for (std::size_t i = 0; i < body.size(); ++i) {
    const Vec3 x = body.position[i] - centre;
    for (const Mode& m : modes) field[i] += m.amplitude * std::sin(m.k.dot(x) + m.phase);
    mass += body.mass[i];
    momentum += body.mass[i] * field[i];
  }
  const Vec3 drift = momentum / mass;
  for (std::size_t i = 0; i < body.size(); ++i) {
    field[i] -= drift;
    sum2 += body.mass[i] * field[i].squaredNorm();
  }
  const double scale = rms_speed / std::sqrt(sum2 / mass);
  for (std::size_t i = 0; i < body.size(); ++i) body.velocity[i] += scale * field[i];
}

void add_rotation(Particles& body, double angular_speed) {
  const Vec3 centre = centre_of_mass(body);
  const Vec3 omega(0, 0, angular_speed);
  for (std::size_t i = 0; i < body.size(); ++i)
    body.velocity[i] += omega.cross(body.position[i] - centre);
}

double rotation_for_energy_ratio(double beta, double mass, double radius, double G) {
  return std::sqrt(3.0 * beta * G * mass / (radius * radius * radius));
}

}  // namespace sphlab::ic
