#include "sim/analytic/gsl_support.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_roots.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace sphlab::analytic::detail {

namespace {

double call(double x, void* params) {
  return (*static_cast<const std::function<double(double)>*>(params))(x);
}

gsl_function as_gsl_function(const std::function<double(double)>& f) {
  return {call, const_cast<std::function<double(double)>*>(&f)};
}

void check(int status, const char* what) {
  if (status != GSL_SUCCESS)
    throw std::runtime_error(std::string(what) + ": " + gsl_strerror(status));
}

}  // namespace

double integrate(const std::function<double(double)>& f, double a, double b, double epsrel) {
  // 100 intervals is GSL's recommendation for most integrands; CQUAD recycles them when full.
  const std::unique_ptr<gsl_integration_cquad_workspace,
                        decltype(&gsl_integration_cquad_workspace_free)>
      workspace(gsl_integration_cquad_workspace_alloc(100), gsl_integration_cquad_workspace_free);
  const gsl_function function = as_gsl_function(f);
  double result = 0, error = 0;
  std::size_t evaluations = 0;
  check(gsl_integration_cquad(&function, a, b, 0, epsrel, workspace.get(), &result, &error,
                              &evaluations),
        "quadrature");
  return result;
}

double find_root(const std::function<double(double)>& f, double lower, double upper,
                 double epsrel) {
  const std::unique_ptr<gsl_root_fsolver, decltype(&gsl_root_fsolver_free)> solver(
      gsl_root_fsolver_alloc(gsl_root_fsolver_brent), gsl_root_fsolver_free);
  gsl_function function = as_gsl_function(f);
  check(gsl_root_fsolver_set(solver.get(), &function, lower, upper), "root bracket");
  // Brent halves the bracket at worst every few steps: 200 iterations reach any double precision.
  for (int iteration = 0; iteration < 200; ++iteration) {
    check(gsl_root_fsolver_iterate(solver.get()), "root iteration");
    const double lo = gsl_root_fsolver_x_lower(solver.get());
    const double hi = gsl_root_fsolver_x_upper(solver.get());
    if (gsl_root_test_interval(lo, hi, 0, epsrel) == GSL_SUCCESS)
      return gsl_root_fsolver_root(solver.get());
  }
  throw std::runtime_error("root finding did not converge");
}

}  // namespace sphlab::analytic::detail
