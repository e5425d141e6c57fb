#include "sim/analytic/kernel_integrals.hpp"

#include <gsl/gsl_integration.h>

#include <cmath>
#include <memory>

#include "common/constants.hpp"
#include "sim/analytic/gsl_support.hpp"

namespace sphlab::analytic {

using constants::pi;

double kernel_volume_integral(const RadialFunction& kernel, double h) {
  return 4 * pi * detail::integrate([&](double r) { return r * r * kernel(r, h); }, 0, h);
}

double kernel_gradient_moment(const RadialFunction& gradient, double h) {
  return 4 * pi / 3 * detail::integrate([&](double r) { return r * r * r * gradient(r, h); }, 0, h);
}

double kernel_gradient_norm_integral(const RadialFunction& gradient, double h) {
  return 4 * pi *
         detail::integrate([&](double r) { return r * r * std::abs(gradient(r, h)); }, 0, h);
}

double kernel_gradient_norm_from_kernel(const RadialFunction& kernel, double h) {
  return 8 * pi * detail::integrate([&](double r) { return r * kernel(r, h); }, 0, h);
}

double radial_fourier_transform(const RadialFunction& f, double k, double h) {
  if (k == 0) return kernel_volume_integral(f, h);
  const std::unique_ptr<gsl_integration_glfixed_table, decltype(&gsl_integration_glfixed_table_free)>
      rule(gsl_integration_glfixed_table_alloc(20), gsl_integration_glfixed_table_free);
  const int pieces = 2 * (static_cast<int>(std::ceil(k * h / (2 * pi))) + 1);
  const double width = h / pieces;
  double sum = 0;
  for (int piece = 0; piece < pieces; ++piece)
    for (std::size_t node = 0; node < 20; ++node) {
      double x = 0, weight = 0;
      gsl_integration_glfixed_point(piece * width, (piece + 1) * width, node, &x, &weight,
                                    rule.get());
      sum += weight * x * f(x, h) * std::sin(k * x);
    }
  return 4 * pi * sum / k;
}

double kernel_column_integral(const RadialFunction& kernel, double projected_distance, double h) {
  const double R = std::abs(projected_distance);
  if (R >= h) return 0;
  const double half_chord = std::sqrt(h * h - R * R);
  return 2 *
         detail::integrate([&](double z) { return kernel(std::hypot(R, z), h); }, 0, half_chord);
}

double kernel_column_area_integral(const RadialFunction& kernel, double h) {
  return 2 * pi *
         detail::integrate([&](double R) { return R * kernel_column_integral(kernel, R, h); }, 0,
                           h);
}

}  // namespace sphlab::analytic
