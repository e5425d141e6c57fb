#include "sim/analytic/jeans.hpp"

#include <cmath>

#include "common/constants.hpp"

namespace sphlab::analytic {

using constants::pi;

IsothermalGas IsothermalGas::from_temperature(double temperature, double mean_molecular_weight) {
  return {constants::k_B * temperature / (mean_molecular_weight * constants::m_H)};
}

double jeans_mass_thesis(const IsothermalGas& gas, double density, double G) {
  return std::pow(5 * gas.sound_speed_squared / (2 * G), 1.5) / std::sqrt(4 * pi * density / 3);
}

double jeans_mass_virial(const IsothermalGas& gas, double density, double G) {
  return std::pow(5 * gas.sound_speed_squared / G, 1.5) * std::sqrt(3 / (4 * pi * density));
}

double jeans_radius_virial(const IsothermalGas& gas, double density, double G) {
  return std::sqrt(15 * gas.sound_speed_squared / (4 * pi * G * density));
}

double jeans_length(const IsothermalGas& gas, double density, double G) {
  return std::sqrt(pi * gas.sound_speed_squared / (G * density));
}

double uniform_sphere_radius(double mass, double density) {
  return std::cbrt(3 * mass / (4 * pi * density));
}

}  // namespace sphlab::analytic
