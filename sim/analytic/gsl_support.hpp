#pragma once

// Private to validate/analytic: GSL's quadrature and bracketing root finder behind std::function.
// GSL's default error handler aborts; the callers pass well-posed problems (finite integrands on
// finite intervals, brackets with a sign change), and any status other than success that a caller's
// own handler lets through becomes an exception.
#include <functional>

namespace sphlab::analytic::detail {

// int_a^b f(x) dx by GSL's doubly adaptive CQUAD (Clenshaw-Curtis rules; copes with kinks and
// endpoint singularities such as the spiky kernel's gradient), to relative accuracy epsrel.
double integrate(const std::function<double(double)>& f, double a, double b, double epsrel = 1e-11);

// The root of f in [lower, upper], where f(lower) and f(upper) differ in sign, by GSL's Brent
// solver, to relative accuracy epsrel.
double find_root(const std::function<double(double)>& f, double lower, double upper,
                 double epsrel = 1e-14);

}  // namespace sphlab::analytic::detail
