#include "sim/analytic/roche.hpp"

#include <cmath>
#include <stdexcept>

namespace sphlab::analytic {

double roche_coefficient(RocheSatellite satellite) {
  switch (satellite) {
    case RocheSatellite::rigid:
      return std::cbrt(2.0);
    case RocheSatellite::fluid:
      return 2.44;
    case RocheSatellite::incompressible_synchronous:
      return 2.455;
  }
  throw std::invalid_argument("unknown kind of Roche satellite");
}

double roche_limit(RocheSatellite satellite, double planet_radius, double planet_density,
                   double satellite_density) {
  return roche_coefficient(satellite) * planet_radius *
         std::cbrt(planet_density / satellite_density);
}

double roche_limit_from_masses(RocheSatellite satellite, double satellite_radius,
                               double planet_mass, double satellite_mass) {
  return roche_coefficient(satellite) * satellite_radius * std::cbrt(planet_mass / satellite_mass);
}

}  // namespace sphlab::analytic

namespace sphlab::analytic {

double roche_lobe_radius(double mass_ratio, double separation) {
  const double q23 = std::cbrt(mass_ratio * mass_ratio);
  return separation * 0.49 * q23 / (0.6 * q23 + std::log1p(std::cbrt(mass_ratio)));
}

double roche_lobe_filling_distance(double satellite_radius, double planet_mass,
                                   double satellite_mass) {
  return satellite_radius / roche_lobe_radius(satellite_mass / planet_mass, 1.0);
}

}  // namespace sphlab::analytic
