#include "sim/analytic/sedov.hpp"

#include <cmath>
#include <stdexcept>

#include "common/constants.hpp"
#include "sim/analytic/gsl_support.hpp"

namespace sphlab::analytic {

SedovTaylor::SedovTaylor(double gamma) : gamma_(gamma) {
  if (!(gamma > 1 && gamma < 2))
    throw std::invalid_argument("the Sedov-Taylor closed form needs 1 < gamma < 2");
  const double g = gamma;
  nu1_ = -(13 * g * g - 7 * g + 12) / ((3 * g - 1) * (2 * g + 1));
  nu2_ = 5 * (g - 1) / (2 * g + 1);
  nu3_ = 3 / (2 * g + 1);
  nu4_ = -nu1_ / (2 - g);
  nu5_ = -2 / (2 - g);

  // The energy integral over w instead of x = r / R: dx = x (d ln x / dw) dw, from the centre
  // (w = 0, x = 0) to the shock (x = 1). The integrand's endpoint singularity at the centre,
  // w^(nu2 + nu3 - 2), is integrable; CQUAD copes with it.
  const auto integrand = [&](double w) {
    const double V = (1 + w) / g, x = radius_fraction(w);
    const double dlnx_dw =
        0.2 * (-2 / (g * V) - nu1_ * (3 * g - 1) / (g * (5 - (3 * g - 1) * V)) + nu2_ / w);
    return compression(w) * (0.5 * V * V + sound_speed_factor(w) / (g * (g - 1))) *
           std::pow(x, 5) * dlnx_dw;
  };
  const double integral = detail::integrate(integrand, 0, (g - 1) / (g + 1), 1e-10);
  xi0_ = std::pow(16 * constants::pi / 25 * integral, -0.2);
}

double SedovTaylor::radius_fraction(double w) const {
  const double g = gamma_, V = (1 + w) / g;
  const double x5 = std::pow((g + 1) * V / 2, -2) *
                    std::pow((g + 1) / (7 - g) * (5 - (3 * g - 1) * V), nu1_) *
                    std::pow((g + 1) / (g - 1) * w, nu2_);
  return std::pow(x5, 0.2);
}

double SedovTaylor::compression(double w) const {
  const double g = gamma_, V = (1 + w) / g;
  return (g + 1) / (g - 1) * std::pow((g + 1) / (g - 1) * w, nu3_) *
         std::pow((g + 1) / (7 - g) * (5 - (3 * g - 1) * V), nu4_) *
         std::pow((g + 1) / (g - 1) * (1 - V), nu5_);
}

double SedovTaylor::sound_speed_factor(double w) const {
  const double g = gamma_, V = (1 + w) / g;
  return g * (g - 1) * (1 - V) * V * V / (2 * w);
}

// r / R rises monotonically with w from the centre to the shock: the root is bracketed in
// ln w between the smallest normal double's logarithm and the shock's.
double SedovTaylor::w_at(double x) const {
  const double shock = (gamma_ - 1) / (gamma_ + 1);
  if (x >= 1) return shock;
  const double lo = std::log(1e-300), hi = std::log(shock);
  if (radius_fraction(std::exp(lo)) >= x) return std::exp(lo);
  return std::exp(detail::find_root([&](double lw) { return radius_fraction(std::exp(lw)) - x; },
                                    lo, hi, 1e-14));
}

double SedovTaylor::shock_radius(double energy, double density, double time) const {
  return xi0_ * std::pow(energy * time * time / density, 0.2);
}

SedovTaylor::State SedovTaylor::state(double r, double time, double energy, double density) const {
  const double R = shock_radius(energy, density, time);
  if (r > R) return {density, 0, 0};
  // At the centre itself the density and velocity vanish and the pressure is that of the
  // isobaric core: its value at the smallest radius the parametrisation reaches.
  const double x = std::max(r / R, radius_fraction(1e-300));
  const double w = w_at(x), g = gamma_;
  const double rho = density * compression(w);
  const double c2 = 4 * (x * R) * (x * R) / (25 * time * time) * sound_speed_factor(w);
  return {r > 0 ? rho : 0, 2 * r / (5 * time) * (1 + w) / g, rho * c2 / g};
}

}  // namespace sphlab::analytic
