#include "sim/analytic/shear_layer.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace sphlab::analytic {

namespace {

using Complex = std::complex<double>;

// One side's integration: the variable t runs from -half_width to 0 and y = side * t, so that
// the lower side (side = +1, y rising to 0) and the upper one (side = -1, y falling to 0) share
// one system.
struct Side {
  const ShearProfile* profile;
  double wavenumber;
  Complex c;
  double side;
};

// State (Re phi, Im phi, Re Psi, Im Psi), Psi = rho ((U - c) phi' - U' phi):
//   phi' = (Psi / rho + U' phi) / (U - c),   Psi' = k^2 rho (U - c) phi   (d/dy).
int rayleigh_rhs(double t, const double state[], double derivative[], void* params) {
  const Side& s = *static_cast<const Side*>(params);
  const double y = s.side * t;
  const double rho = s.profile->density(y), u = s.profile->velocity(y), shear = s.profile->shear(y);
  const Complex phi(state[0], state[1]), psi(state[2], state[3]);
  const Complex relative = u - s.c;
  const Complex dphi = s.side * (psi / rho + shear * phi) / relative;
  const Complex dpsi = s.side * s.wavenumber * s.wavenumber * rho * relative * phi;
  derivative[0] = dphi.real();
  derivative[1] = dphi.imag();
  derivative[2] = dpsi.real();
  derivative[3] = dpsi.imag();
  return GSL_SUCCESS;
}

struct DriverDeleter {
  void operator()(gsl_odeiv2_driver* driver) const { gsl_odeiv2_driver_free(driver); }
};

// Psi / phi at y = 0 of the solution that decays away from the layer on one side: where the
// profile is uniform that solution is exp(-k |y|), so phi' = -k sign(y) phi there.
Complex impedance_at_centre(const ShearProfile& profile, double k, Complex c, double side) {
  Side s{&profile, k, c, side};
  gsl_odeiv2_system system{rayleigh_rhs, nullptr, 4, &s};
  const std::unique_ptr<gsl_odeiv2_driver, DriverDeleter> driver(gsl_odeiv2_driver_alloc_y_new(
      &system, gsl_odeiv2_step_rk8pd, 1e-3 * profile.half_width, 1e-14, 1e-11));
  const double y0 = -side * profile.half_width;
  const double rho = profile.density(y0), shear = profile.shear(y0);
  const Complex phi = 1, dphi = side * k;  // d/dy of exp(k side y)
  const Complex psi = rho * ((profile.velocity(y0) - c) * dphi - shear * phi);
  double state[4] = {phi.real(), phi.imag(), psi.real(), psi.imag()};
  double t = -profile.half_width;
  const int status = gsl_odeiv2_driver_apply(driver.get(), &t, 0.0, state);
  if (status != GSL_SUCCESS)
    throw std::runtime_error(std::string("shear-layer mode: integration failed: ") +
                             gsl_strerror(status));
  return Complex(state[2], state[3]) / Complex(state[0], state[1]);
}

// Zero where the two sides' solutions join smoothly: phi and Psi continuous at y = 0 up to one
// factor, i.e. equal Psi / phi. Analytic in c away from U(y) = c.
Complex mismatch(const ShearProfile& profile, double k, Complex c) {
  return impedance_at_centre(profile, k, c, 1) - impedance_at_centre(profile, k, c, -1);
}

}  // namespace

ShearProfile mcnally_profile(double rho_below, double rho_above, double u_below, double u_above,
                             double smoothing) {
  const double rho_m = (rho_below - rho_above) / 2, u_m = (u_below - u_above) / 2;
  ShearProfile p;
  // Below: rho_below - rho_m e^(y/L); above: rho_above + rho_m e^(-y/L) (and U alike).
  p.density = [=](double y) {
    return y < 0 ? rho_below - rho_m * std::exp(y / smoothing)
                 : rho_above + rho_m * std::exp(-y / smoothing);
  };
  p.velocity = [=](double y) {
    return y < 0 ? u_below - u_m * std::exp(y / smoothing)
                 : u_above + u_m * std::exp(-y / smoothing);
  };
  p.shear = [=](double y) { return -u_m / smoothing * std::exp(-std::abs(y) / smoothing); };
  // exp(-30) = 1e-13: uniform to round-off beyond.
  p.half_width = 30 * smoothing;
  return p;
}

double vortex_sheet_rate(double rho_below, double rho_above, double velocity_jump,
                         double wavenumber) {
  return wavenumber * std::abs(velocity_jump) * std::sqrt(rho_below * rho_above) /
         (rho_below + rho_above);
}

ShearMode shear_layer_mode(const ShearProfile& profile, double wavenumber, Complex guess) {
  // Secant iteration: superlinear for an analytic function with a simple root.
  Complex c0 = guess, c1 = guess * Complex(1.02, 0.01);
  Complex f0 = mismatch(profile, wavenumber, c0), f1 = mismatch(profile, wavenumber, c1);
  for (int iteration = 1; iteration <= 60; ++iteration) {
    if (f1 == f0) break;
    const Complex c2 = c1 - f1 * (c1 - c0) / (f1 - f0);
    c0 = c1;
    f0 = f1;
    c1 = c2;
    if (std::abs(c1 - c0) <= 1e-12 * std::abs(c1) + 1e-15) {
      // Im c at round-off is the neutral limit U(y) = c, where the matching is trivially met.
      if (!(c1.imag() > 1e-9 * std::abs(guess)))
        throw std::runtime_error("shear-layer mode: no growing mode near the guess (Im c = " +
                                 std::to_string(c1.imag()) + ")");
      return {c1, wavenumber * c1.imag(), iteration};
    }
    f1 = mismatch(profile, wavenumber, c1);
  }
  throw std::runtime_error("shear-layer mode: the secant iteration did not converge");
}

ShearMode shear_layer_mode(const ShearProfile& profile, double wavenumber) {
  // The vortex sheet's c for the profile's far states.
  const double y = profile.half_width;
  const double rho1 = profile.density(-y), rho2 = profile.density(y);
  const double u1 = profile.velocity(-y), u2 = profile.velocity(y);
  const Complex sheet((rho1 * u1 + rho2 * u2) / (rho1 + rho2),
                      std::sqrt(rho1 * rho2) * std::abs(u1 - u2) / (rho1 + rho2));
  return shear_layer_mode(profile, wavenumber, sheet);
}

}  // namespace sphlab::analytic
