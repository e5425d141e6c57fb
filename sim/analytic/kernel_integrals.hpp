#pragma once

#include <functional>

namespace sphlab::analytic {

// SPH kernel integrals by GSL quadrature, for a spherically symmetric kernel W(r, h) given as a
// radial function with compact support r <= h (the thesis's h is the support radius, §3.5; the
// integrals stop there). A gradient is given as the radial derivative dW/dr(r, h), so that
// grad W = (dW/dr) r_vec / r; for sim/kernels that is r * gradient_factor(r^2, h).
using RadialFunction = std::function<double(double r, double h)>;

// int W dV = 4 pi int_0^h r^2 W dr: 1 for a normalised kernel (thesis eq. 16).
double kernel_volume_integral(const RadialFunction& kernel, double h);

// The first moment of the gradient, (1/3) int r_vec . grad W dV = (4 pi / 3) int_0^h r^3 dW/dr dr.
// Integrating by parts it is [r^3 W] - int W dV, so it is -1 exactly when the kernel is normalised,
// vanishes at h and the gradient is its derivative: the condition for SPH gradients of a linear
// field to be exact in the continuum limit, int x_a d_b W dV = -delta_ab (the consistency
// conditions of Liu & Liu 2003, ch. 3, the thesis's SPH reference).
double kernel_gradient_moment(const RadialFunction& gradient, double h);

// int |grad W| dV = 4 pi int_0^h r^2 |dW/dr| dr. For a kernel that falls monotonically to zero
// at h, integrating by parts gives 8 pi int_0^h r W dr, a check of a gradient against its kernel
// that weights the centre more than the moment above (e.g. 6/h for the spiky kernel, eq. 23-24).
double kernel_gradient_norm_integral(const RadialFunction& gradient, double h);
double kernel_gradient_norm_from_kernel(const RadialFunction& kernel, double h);  // 8 pi int r W dr

// The 3-D Fourier transform of a radial function f with support h,
//   F(k) = int f(|x|) exp(-i k.x) dV = (4 pi / k) int_0^h r f(r) sin(k r) dr,  F(0) = int f dV,
// by 20-point Gauss-Legendre rules on an even number of equal pieces, each at most half a period
// of the sine: exact to round-off for the piecewise polynomial kernels (the cubic spline's break
// at h/2 falls on a piece boundary). By Poisson's summation formula a lattice sum is
//   V_cell sum_j f(x_j - x_0) = sum over the reciprocal lattice G of F(|G|),
// so the error of an SPH sum on a uniform lattice is sum_{G != 0} F(|G|) and bounded by the sum
// of |F| over those vectors.
double radial_fourier_transform(const RadialFunction& f, double k, double h);

// The column (2-D projected) kernel of a 3-D kernel at projected distance R:
//   Sigma(R, h) = int W((R^2 + z^2)^(1/2), h) dz = 2 int_0^((h^2 - R^2)^(1/2)) W dz,
// zero for R >= h. Column densities are sums of m Sigma; for poly6 (eq. 22) it is
// 9 / (2 pi h^9) (h^2 - R^2)^(7/2).
double kernel_column_integral(const RadialFunction& kernel, double projected_distance, double h);

// int Sigma dA = 2 pi int_0^h R Sigma(R, h) dR: 1 when the 3-D kernel is normalised, which checks
// a projection the renderer may tabulate.
double kernel_column_area_integral(const RadialFunction& kernel, double h);

}  // namespace sphlab::analytic
