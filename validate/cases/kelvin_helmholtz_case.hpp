#pragma once

// The Kelvin-Helmholtz instability of McNally, Lyra & Passy (2012, ApJS 201, 18) with a sharp
// interface (kelvin_helmholtz_case.cpp): the growth rate of the seeded mode against linear
// theory, for each compared SPH method and the modern one without its conductivity.
#include <string>
#include <vector>

#include "validate/cases/context.hpp"
#include "validate/cases/hydro_methods.hpp"
#include "validate/report/report.hpp"

namespace sphlab::validation {

struct KelvinHelmholtzSettings {
  // Close-packed (fcc) lattice cells per unit length, one lattice over the box (the dense gas's
  // particles twice as heavy).
  std::vector<int> resolutions = {24, 32, 48};
  std::vector<HydroMethod> methods;  // kelvin_helmholtz_settings: the compared three and more
  double gamma = 5.0 / 3.0;
  // McNally et al.'s layer grows at half the vortex sheet's rate: the mode reaches fit_until
  // near t = 1.5 at n = 48.
  double end_time = 1.6;
  double sample_interval = 0.02;
  // The growth rate is fitted to ln M(t) from fit_from until M first reaches fit_until (or the
  // end): after the seeded v_y has rearranged itself into the growing eigenmode, before the
  // mode saturates (McNally et al. 2012, fig. 4).
  double fit_from = 0.3;
  double fit_until = 0.1;
  // The guards (the coarsest resolution's rate against its value when written) fit the same
  // window ended here at the latest, which both tiers run to.
  double guard_until = 1.0;
};
KelvinHelmholtzSettings kelvin_helmholtz_settings(Tier tier);

struct KelvinHelmholtzRun {
  std::string method;
  int cells = 0;
  double spacing = 0;         // (m / rho)^(1/3) in the light gas
  double contrast = 0;        // dense over light
  double linear_rate = 0;     // the layer's (sim/analytic/shear_layer.hpp)
  double growth_rate = 0;     // fitted
  double guard_rate = 0;      // fitted over the guards' window
  double fit_start = 0, fit_end = 0;
  std::size_t particles = 0;
  long steps = 0;
  bool reached_end = false;
  double seconds = 0;
  std::vector<double> t, amplitude;  // McNally et al.'s mode amplitude M(t)
  std::vector<double> x, y;          // the dense gas's particles at the end (one z layer)
};
KelvinHelmholtzRun kelvin_helmholtz_run(Context& context, const KelvinHelmholtzSettings& settings,
                                        const HydroMethod& method, int cells, bool record = true);
report::Case kelvin_helmholtz_case(Context& context, const KelvinHelmholtzSettings& settings);

}  // namespace sphlab::validation
