#include "sim/analytic/collapse.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/constants.hpp"
#include "sim/analytic/gsl_support.hpp"

namespace sphlab::analytic {

namespace {

using constants::pi;

// x - sin x without the cancellation of the direct form at small x (where it is x^3 / 6): the
// alternating Taylor series sum_k (-1)^k x^(2k+3) / (2k+3)! for x < 1, whose terms fall below
// 1e-17 of the sum by k = 8.
double x_minus_sin_x(double x) {
  if (x >= 1) return x - std::sin(x);
  double term = x * x * x / 6, sum = 0;
  for (int k = 0; k < 10; ++k) {
    sum += term;
    term *= -x * x / ((2 * k + 4) * (2 * k + 5));
  }
  return sum;
}

void require_time_fraction(double tau) {
  if (!(tau >= 0 && tau <= 1))
    throw std::domain_error("homologous collapse: t / t_ff must lie in [0, 1]");
}

// The solution in gamma = pi/2 - beta, which measures the time left to the singularity:
//   R / R0 = sin^2 gamma,   (pi / 2)(1 - tau) = gamma - sin gamma cos gamma,
// the right side evaluated as (2 gamma - sin 2 gamma) / 2 without cancellation, so that R stays
// accurate to full relative precision as tau -> 1, where R ~ R0 gamma^2 and
// gamma ~ (3 pi (1 - tau) / 4)^(1/3).
double time_left_angle(double tau) {
  const auto time_left = [](double gamma) { return 0.5 * x_minus_sin_x(2 * gamma); };
  const double target = 0.5 * pi * (1 - tau);
  if (target <= 0) return 0;
  // At tau = 0 the root is the bracket's end, where round-off may leave no sign change.
  if (target >= time_left(0.5 * pi)) return 0.5 * pi;
  return detail::find_root([&](double gamma) { return time_left(gamma) - target; }, 0, 0.5 * pi);
}

}  // namespace

double free_fall_time(double density, double G) {
  return std::sqrt(3 * pi / (32 * G * density));
}

double collapse_radius_fraction(double tau) {
  require_time_fraction(tau);
  const double s = std::sin(time_left_angle(tau));
  return s * s;
}

double collapse_time_fraction(double radius_fraction) {
  if (!(radius_fraction >= 0 && radius_fraction <= 1))
    throw std::domain_error("homologous collapse: R / R0 must lie in [0, 1]");
  const double beta = std::acos(std::sqrt(radius_fraction));
  return (2 / pi) * (beta + std::sin(beta) * std::cos(beta));
}

double collapse_velocity_fraction(double tau) {
  require_time_fraction(tau);
  if (tau == 0) return 0;  // exactly at rest, where cot(pi/2) would leave round-off
  const double gamma = time_left_angle(tau);
  if (gamma == 0) return -std::numeric_limits<double>::infinity();
  return -0.5 * pi * std::cos(gamma) / std::sin(gamma);  // -(pi/2) tan beta = -(pi/2) cot gamma
}

}  // namespace sphlab::analytic
