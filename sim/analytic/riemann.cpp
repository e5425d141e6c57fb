#include "sim/analytic/riemann.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sphlab::analytic {

namespace {

double sound_speed(const GasState& s, double gamma) { return std::sqrt(gamma * s.pressure / s.density); }

// Newton's iteration stops when the pressure changes by less than this relative amount (Toro
// uses 1e-6; the tests compare with his five-digit tables, the validation with SPH's errors of
// a percent, so this is far below both).
constexpr double pressure_tolerance = 1e-13;
constexpr int max_iterations = 100;

}  // namespace

RiemannSolution::RiemannSolution(GasState left, GasState right, double gamma) : gamma_(gamma) {
  if (!(gamma > 1) || !(left.density > 0) || !(right.density > 0) || !(left.pressure > 0) ||
      !(right.pressure > 0))
    throw std::invalid_argument("a Riemann problem needs gamma > 1 and positive densities and pressures");
  left_ = {left, sound_speed(left, gamma)};
  right_ = {right, sound_speed(right, gamma)};
  const double du = right.velocity - left.velocity;
  // Toro eq. 4.40: beyond this the rarefactions leave vacuum between them.
  if (2 / (gamma - 1) * (left_.sound_speed + right_.sound_speed) <= du)
    throw std::domain_error("the Riemann problem's states generate a vacuum");

  // The primitive-variable guess (Toro eq. 4.47), then Newton on f_L + f_R + du = 0 (eq. 4.44).
  double p = std::max(1e-12 * std::min(left.pressure, right.pressure),
                      0.5 * (left.pressure + right.pressure) -
                          0.125 * du * (left.density + right.density) *
                              (left_.sound_speed + right_.sound_speed));
  for (int i = 0; i < max_iterations; ++i) {
    double dl = 0, dr = 0;
    const double f = wave_function(left_, p, &dl) + wave_function(right_, p, &dr) + du;
    const double next = std::max(p - f / (dl + dr), 1e-3 * p);  // a step may not leave p > 0
    const double change = 2 * std::abs(next - p) / (next + p);
    p = next;
    if (change < pressure_tolerance) break;
  }
  p_star_ = p;
  u_star_ = 0.5 * (left.velocity + right.velocity) +
            0.5 * (wave_function(right_, p, nullptr) - wave_function(left_, p, nullptr));
}

double RiemannSolution::wave_function(const Side& k, double p, double* derivative) const {
  const double g = gamma_, rho = k.state.density, pk = k.state.pressure, c = k.sound_speed;
  if (p > pk) {  // a shock
    const double a = 2 / ((g + 1) * rho), b = (g - 1) / (g + 1) * pk;
    const double root = std::sqrt(a / (p + b));
    if (derivative) *derivative = root * (1 - 0.5 * (p - pk) / (b + p));
    return (p - pk) * root;
  }
  const double ratio = p / pk;  // a rarefaction
  if (derivative) *derivative = std::pow(ratio, -(g + 1) / (2 * g)) / (rho * c);
  return 2 * c / (g - 1) * (std::pow(ratio, (g - 1) / (2 * g)) - 1);
}

// Toro eq. 4.53 (shock) and 4.60 (rarefaction).
double RiemannSolution::star_density_left() const {
  const double g = gamma_, ratio = p_star_ / left_.state.pressure;
  if (ratio > 1) return left_.state.density * (ratio + (g - 1) / (g + 1)) / ((g - 1) / (g + 1) * ratio + 1);
  return left_.state.density * std::pow(ratio, 1 / g);
}

double RiemannSolution::star_density_right() const {
  const double g = gamma_, ratio = p_star_ / right_.state.pressure;
  if (ratio > 1) return right_.state.density * (ratio + (g - 1) / (g + 1)) / ((g - 1) / (g + 1) * ratio + 1);
  return right_.state.density * std::pow(ratio, 1 / g);
}

GasState RiemannSolution::sample(double s) const {
  if (s <= u_star_) return sample_side(left_, s, -1);
  return sample_side(right_, s, +1);
}

// One side of the contact, written once for both with `sign` = -1 (left) or +1 (right): the
// right side is the left one mirrored, x -> -x and u -> -u (Toro §4.5, Figures 4.14 and 4.15).
GasState RiemannSolution::sample_side(const Side& k, double s, double sign) const {
  const double g = gamma_, rho = k.state.density, u = k.state.velocity, p = k.state.pressure,
               c = k.sound_speed;
  const double star_density = sign < 0 ? star_density_left() : star_density_right();
  const GasState star{star_density, u_star_, p_star_};
  // In the mirrored frame every side is a left side: speeds and s change sign.
  const double um = sign * -u, sm = sign * -s, ustar = sign * -u_star_;
  if (p_star_ > p) {
    const double shock = um - c * std::sqrt((g + 1) / (2 * g) * p_star_ / p + (g - 1) / (2 * g));
    return sm <= shock ? k.state : star;
  }
  const double head = um - c;
  const double c_star = c * std::pow(p_star_ / p, (g - 1) / (2 * g));
  const double tail = ustar - c_star;
  if (sm <= head) return k.state;
  if (sm >= tail) return star;
  // Inside the fan (Toro eq. 4.56 for the left side).
  const double factor = 2 / (g + 1) + (g - 1) / ((g + 1) * c) * (um - sm);
  const double velocity = 2 / (g + 1) * (c + (g - 1) / 2 * um + sm);
  return {rho * std::pow(factor, 2 / (g - 1)), sign * -velocity, p * std::pow(factor, 2 * g / (g - 1))};
}

}  // namespace sphlab::analytic
