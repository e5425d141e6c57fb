#include "sim/analytic/lane_emden.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "common/constants.hpp"

namespace sphlab::analytic {

namespace {

using constants::pi;

// theta^n for theta >= 0 only: past the surface the equation is continued with theta^n = 0, which
// keeps the Newton iterations for xi_1 below well defined for non-integer n.
double theta_power(double theta, double n) {
  return std::pow(std::max(theta, 0.0), n);
}

int lane_emden_rhs(double xi, const double y[], double dydxi[], void* params) {
  const double n = *static_cast<const double*>(params);
  dydxi[0] = y[1];
  dydxi[1] = -theta_power(y[0], n) - 2.0 * y[1] / xi;
  return GSL_SUCCESS;
}

struct DriverDeleter {
  void operator()(gsl_odeiv2_driver* driver) const { gsl_odeiv2_driver_free(driver); }
};

void require_polytrope_index(double n) {
  // n = 0 (incompressible) has no P = K rho^(1+1/n); n >= 5 has no surface.
  if (!(n > 0) || n >= 5) throw std::invalid_argument("polytrope index must be in (0, 5)");
}

}  // namespace

LaneEmden::LaneEmden(double n, double xi_max) : n_(n) {
  if (!(n >= 0)) throw std::invalid_argument("Lane-Emden index must be >= 0");
  if (!(xi_max > 0)) throw std::invalid_argument("Lane-Emden xi_max must be positive");
  if (n >= 5 && !(xi_max < std::numeric_limits<double>::infinity()))
    throw std::invalid_argument("Lane-Emden n >= 5 has no surface: give xi_max");
  gsl_odeiv2_system system{lane_emden_rhs, nullptr, 2, &n_};
  const std::unique_ptr<gsl_odeiv2_driver, DriverDeleter> driver(
      gsl_odeiv2_driver_alloc_y_new(&system, gsl_odeiv2_step_rk8pd, 1e-6, 1e-13, 1e-13));
  const auto integrate = [&](double& from, double to, double y[2]) {
    if (gsl_odeiv2_driver_apply(driver.get(), &from, to, y) != GSL_SUCCESS)
      throw std::runtime_error("Lane-Emden integration failed");
  };
  // Start off the singular centre with the series theta = 1 - xi^2/6 + n xi^4/120.
  double xi = std::min(1e-4, xi_max);
  double y[2] = {1 - xi * xi / 6 + n * xi * xi * xi * xi / 120, -xi / 3 + n * xi * xi * xi / 30};
  xi_.push_back(0);
  theta_.push_back(1);
  dtheta_.push_back(0);
  const double step = 1e-3;
  while (y[0] > 0 && xi < xi_max) {
    xi_.push_back(xi);
    theta_.push_back(y[0]);
    dtheta_.push_back(y[1]);
    integrate(xi, std::min(xi + step, xi_max), y);
  }
  if (y[0] > 0) {  // reached xi_max first
    xi_.push_back(xi);
    theta_.push_back(y[0]);
    dtheta_.push_back(y[1]);
    return;
  }
  // The zero lies in the last step. theta is convex there (theta'' = -2 theta'/xi > 0 at the
  // surface), so Newton iterates from the last positive point rise monotonically to xi_1; each
  // re-integrates from that point and they converge to the integrator's tolerance.
  double estimate = xi_.back() - theta_.back() / dtheta_.back();
  bool converged = false;
  for (int iteration = 0; iteration < 20 && !converged; ++iteration) {
    double x = xi_.back();
    double z[2] = {theta_.back(), dtheta_.back()};
    gsl_odeiv2_driver_reset(driver.get());
    integrate(x, estimate, z);
    const double next = estimate - z[0] / z[1];
    converged = std::abs(next - estimate) < 1e-14 * estimate;
    dtheta_xi1_ = z[1];
    estimate = next;
  }
  if (!converged) throw std::runtime_error("Lane-Emden surface did not converge");
  has_surface_ = true;
  xi1_ = estimate;
  xi_.push_back(xi1_);
  theta_.push_back(0);
  dtheta_.push_back(dtheta_xi1_);
}

void LaneEmden::require_surface() const {
  if (!has_surface_) throw std::logic_error("this Lane-Emden solution stops before its surface");
}

double LaneEmden::first_zero() const {
  require_surface();
  return xi1_;
}

double LaneEmden::surface_slope() const {
  require_surface();
  return dtheta_xi1_;
}

double LaneEmden::second_derivative(double xi, double theta, double dtheta) const {
  // The equation itself; at the centre theta'' = -1/3 (the series above).
  return xi == 0 ? -1.0 / 3.0 : -theta_power(theta, n_) - 2.0 * dtheta / xi;
}

LaneEmden::Sample LaneEmden::interpolate(double xi) const {
  if (xi <= 0) return {1, 0};
  if (xi >= xi_.back()) {
    if (!has_surface_ && xi > xi_.back())
      throw std::domain_error("Lane-Emden solution is tabulated only up to xi_max");
    return {theta_.back(), dtheta_.back()};
  }
  const auto k =
      static_cast<std::size_t>(std::upper_bound(xi_.begin(), xi_.end(), xi) - xi_.begin() - 1);
  const double x0 = xi_[k], x1 = xi_[k + 1], h = x1 - x0;
  const double t = (xi - x0) / h;
  // Cubic Hermite on values and slopes: theta from (theta, theta'), theta' from (theta', theta''),
  // theta'' given by the equation. Error O(h^4) ~ 1e-12 for the 1e-3 table step.
  const double h00 = (1 + 2 * t) * (1 - t) * (1 - t), h10 = t * (1 - t) * (1 - t);
  const double h01 = t * t * (3 - 2 * t), h11 = t * t * (t - 1);
  const auto hermite = [&](double f0, double df0, double f1, double df1) {
    return h00 * f0 + h10 * h * df0 + h01 * f1 + h11 * h * df1;
  };
  const double d2_0 = second_derivative(x0, theta_[k], dtheta_[k]);
  const double d2_1 = second_derivative(x1, theta_[k + 1], dtheta_[k + 1]);
  return {hermite(theta_[k], dtheta_[k], theta_[k + 1], dtheta_[k + 1]),
          hermite(dtheta_[k], d2_0, dtheta_[k + 1], d2_1)};
}

double LaneEmden::theta(double xi) const {
  return interpolate(xi).theta;
}

double LaneEmden::dtheta(double xi) const {
  return interpolate(xi).dtheta;
}

double LaneEmden::mass_fraction(double xi) const {
  if (xi >= first_zero()) return 1.0;
  return xi * xi * dtheta(xi) / (xi1_ * xi1_ * dtheta_xi1_);
}

double lane_emden_n1(double xi) {
  return xi == 0 ? 1.0 : std::sin(xi) / xi;
}
double lane_emden_n5(double xi) {
  return 1.0 / std::sqrt(1.0 + xi * xi / 3.0);
}

Polytrope polytrope_from_radius(double n, double mass, double radius, double G) {
  require_polytrope_index(n);
  const LaneEmden solution(n);
  const double a = radius / solution.first_zero();
  // M = 4 pi a^3 rho_c omega_n, and a^2 = (n+1) K rho_c^(1/n - 1) / (4 pi G) solved for K.
  const double rho_c = mass / (4 * pi * a * a * a * solution.mass_constant());
  const double K = 4 * pi * G * a * a * std::pow(rho_c, 1.0 - 1.0 / n) / (n + 1);
  return {n, K, mass, radius, rho_c};
}

Polytrope polytrope_from_K(double n, double mass, double K, double G) {
  require_polytrope_index(n);
  if (std::abs(n - 3.0) < 1e-12)
    throw std::invalid_argument("an n = 3 polytrope's radius is not set by K and M");
  const LaneEmden solution(n);
  // M = 4 pi omega_n [(n+1) K / (4 pi G)]^(3/2) rho_c^((3-n)/(2n))
  const double scale = std::pow((n + 1) * K / (4 * pi * G), 1.5);
  const double rho_c =
      std::pow(mass / (4 * pi * solution.mass_constant() * scale), 2 * n / (3 - n));
  const double a = std::sqrt((n + 1) * K * std::pow(rho_c, 1.0 / n - 1.0) / (4 * pi * G));
  return {n, K, mass, a * solution.first_zero(), rho_c};
}

PolytropeProfile::PolytropeProfile(const Polytrope& star) : star_(star), solution_(star.n) {
  require_polytrope_index(star.n);
}

double PolytropeProfile::mean_density() const {
  return 3 * star_.mass / (4 * pi * star_.radius * star_.radius * star_.radius);
}

double PolytropeProfile::density(double r) const {
  return star_.central_density * std::pow(solution_.theta(r / scale_length()), star_.n);
}

double PolytropeProfile::pressure(double r) const {
  return star_.K * std::pow(density(r), 1.0 + 1.0 / star_.n);
}

double PolytropeProfile::enclosed_mass(double r) const {
  return star_.mass * solution_.mass_fraction(r / scale_length());
}

}  // namespace sphlab::analytic
