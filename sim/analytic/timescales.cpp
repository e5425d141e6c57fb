#include "sim/analytic/timescales.hpp"

#include <cmath>

#include "common/constants.hpp"

namespace sphlab::analytic {

double dynamical_time(double radius, double mass, double G) {
  return std::sqrt(radius * radius * radius / (G * mass));
}

double circular_orbit_period(double separation, double total_mass, double G) {
  return 2 * constants::pi * std::sqrt(separation * separation * separation / (G * total_mass));
}

double circular_orbit_speed(double separation, double total_mass, double G) {
  return std::sqrt(G * total_mass / separation);
}

}  // namespace sphlab::analytic
