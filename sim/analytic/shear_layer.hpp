#pragma once

// The linear stability of a parallel shear flow U(y) x-hat with density rho(y): inviscid,
// incompressible, no gravity. A perturbation with stream function phi(y) exp(i k (x - c t))
// obeys the Rayleigh equation with variable density (Drazin & Reid 2004, eq. 44.4 with g = 0):
//
//   d/dy [ rho ((U - c) phi' - U' phi) ] = k^2 rho (U - c) phi,
//
// with phi ~ exp(-k |y|) where the profile is uniform. Its unstable eigenvalue c (Im c > 0)
// grows the mode at k Im c. For a vortex sheet (a jump in U and rho) this is Chandrasekhar's
// (1961, ch. XI) k dU sqrt(rho1 rho2) / (rho1 + rho2); a layer of finite width grows more slowly,
// and not at all when it is wider than about a wavelength over 2 pi.
#include <complex>
#include <functional>

namespace sphlab::analytic {

// A shear layer about y = 0: the profile and its derivative dU/dy, uniform outside
// [-half_width, half_width] (the solver starts there, from the uniform flow's decaying modes).
struct ShearProfile {
  std::function<double(double)> density, velocity, shear;
  double half_width = 1;
};

// McNally, Lyra & Passy (2012, ApJS 201, 18, eq. 1-4) about one interface: gas of density
// rho_below moving at u_below for y < 0, rho_above at u_above for y > 0, each relaxing to the
// mean at y = 0 as exp(-|y| / smoothing), so that rho, U and their first derivatives are
// continuous.
ShearProfile mcnally_profile(double rho_below, double rho_above, double u_below, double u_above,
                             double smoothing);

struct ShearMode {
  std::complex<double> phase_speed;  // c; Im c > 0 grows
  double growth_rate = 0;            // k Im c
  int iterations = 0;
};

// The unstable mode of wavenumber k nearest `guess` for c (by default the vortex sheet's
// density-weighted mean speed and its growth: the layer's own mode is the continuation of it),
// by shooting from both sides to y = 0 (GSL's rk8pd at relative accuracy 1e-11) and a secant
// iteration on the matching condition's determinant in the complex c plane. Throws
// std::runtime_error if the iteration does not converge (a stable layer has no such mode).
ShearMode shear_layer_mode(const ShearProfile& profile, double wavenumber,
                           std::complex<double> guess);
ShearMode shear_layer_mode(const ShearProfile& profile, double wavenumber);

// Chandrasekhar's vortex-sheet rate, k |u_above - u_below| sqrt(rho1 rho2) / (rho1 + rho2).
double vortex_sheet_rate(double rho_below, double rho_above, double velocity_jump,
                         double wavenumber);

}  // namespace sphlab::analytic
