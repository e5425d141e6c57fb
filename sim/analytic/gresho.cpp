#include "sim/analytic/gresho.hpp"

#include <cmath>

namespace sphlab::analytic {

double gresho_velocity(double r) {
  if (r < 0.2) return 5 * r;
  if (r < 0.4) return 2 - 5 * r;
  return 0;
}

double gresho_pressure(double r) {
  if (r < 0.2) return 5 + 12.5 * r * r;
  if (r < 0.4) return 9 + 12.5 * r * r - 20 * r + 4 * std::log(5 * r);
  return 3 + 4 * std::log(2.0);
}

}  // namespace sphlab::analytic
