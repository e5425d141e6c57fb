// Polytrope equilibrium: stars of index n = 1, 1.5 and 3 built by the relaxation builder against
// their Lane-Emden structure, then held without drag for 20 dynamical times.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "validate/cases/cases.hpp"
#include "validate/cases/checks.hpp"
#include "validate/cases/conservation.hpp"
#include "validate/cases/measures.hpp"
#include "validate/cases/stars.hpp"

namespace sphlab::validation {

namespace {

// The rms density error the case accepts at N particles (Phantom's measure, measures.hpp).
// n = 1, 1.5: Phantom's own test asks < 0.04 at N = 1000 (test_setstar.f90); smoothing errors
// fall as h ~ N^(-1/3), but the thesis's kernel pair stops improving near 0.022-0.025: spiky's
// gradient of a linear field is 3.7 % short at 57 neighbours (kernel_consistency), so its
// pressure is that much too weak at any N (speed_accuracy_polytrope charts the floor against the
// cubic spline, which keeps converging and meets the goal of 0.02 at N = 1e4).
// n = 3: the kernel smooths the central peak (rho_c = 54 rho_mean, the core radius R / 6.9 only
// ~1.5 smoothing lengths at N = 1000), a bias ~ (h / a)^2 ~ N^(-2/3): twice Phantom's bound at
// N = 1000, falling at that rate.
double density_error_tolerance(double index, std::size_t particles) {
  const double n = static_cast<double>(particles);
  if (index >= 2) return 0.08 * std::pow(1000.0 / n, 2.0 / 3.0);
  return std::max(0.025, 0.04 * std::cbrt(1000.0 / n));
}

std::string density_error_reason(double index) {
  if (index >= 2)
    return "the kernel smooths n = 3's central peak (rho_c = 54 rho_mean, core radius R / 6.9 "
           "about 1.5 h at N = 1000): a bias ~ (h/a)^2 ~ N^(-2/3); 0.08 (1000/N)^(2/3), twice "
           "Phantom's N = 1000 bound for this nine times denser core";
  return "Phantom's own test asks < 0.04 at N = 1000 (test_setstar.f90), falling here as "
         "h ~ N^(-1/3); floored at 0.025 because the thesis's pair (poly6 density, spiky "
         "gradient) stops converging near 0.022-0.025: spiky's gradient of a linear field is "
         "3.7 % short at 57 neighbours (kernel_consistency), so pressure is that much weak at "
         "any N (the cubic spline keeps converging: speed_accuracy_polytrope)";
}

std::string index_label(double index) { return fmt::format("n{:g}", index); }

// Mean of the samples whose time lies in [from, to].
double window_mean(const std::vector<double>& t, const std::vector<double>& v, double from,
                   double to) {
  double sum = 0;
  int count = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= from && t[k] <= to) {
      sum += v[k];
      ++count;
    }
  return count > 0 ? sum / count : report::not_a_number;
}

}  // namespace

PolytropeSettings polytrope_settings(Tier tier) {
  PolytropeSettings s;
  if (tier == Tier::quick)
    s.stars = {{1.0, 1000}, {1.5, 1000}, {3.0, 1000}};
  else
    s.stars = {{1.0, 10000}, {1.5, 3000}, {3.0, 3000}};
  return s;
}

report::Case polytrope_case(Context& context, const PolytropeSettings& settings) {
  report::Case c;
  c.name = "polytrope_equilibrium";
  c.description = fmt::format(
      "Polytropic stars (M = R = G = 1, times in t_dyn = (R^3/GM)^(1/2)) built by "
      "ic::lattice_sphere with the Lane-Emden mass profile and relaxed by ic::relax_body with "
      "drag until E_kin/|E_pot| < 1e-4 (after at least 3 t_dyn), then held without drag for {:g} "
      "t_dyn. n = 1 and 1.5 use the polytropic EOS P = K rho^(1+1/n) (thesis eq. 35); n = 3 uses "
      "an ideal gas with gamma = 5/3 carrying the n = 3 structure, since P = K rho^(4/3) makes the "
      "star's energy zero at every radius (neutrally stable, it would drift in radius with any "
      "error at all). Compared with Lane-Emden: Phantom's rms density error over the particles at "
      "their mass coordinates, over rho_c; held: drift of the 90 %-mass radius and the central "
      "density (mean of the innermost 2 % of the mass), the mean over the last 2 t_dyn against "
      "the first 2. Code defaults: poly6 density, spiky pressure gradient, 57 neighbours, fmm "
      "gravity (theta 0.34) with Plummer softening of a tenth of the mean initial h, Beeman at "
      "C = 0.3.",
      settings.hold_dynamical_times);
  report::Chart profiles{"Relaxed density profiles against Lane-Emden", "r / R", "rho / rho_c",
                         false, false, {},
                         "Lines: Lane-Emden; points: the relaxed SPH stars in equal-mass radial "
                         "bins. The kernel rounds n = 3's central peak and every star's "
                         "surface, where the profile falls over less than a smoothing length."};
  report::Chart drift{"Held stars: radius and central density", "t / t_dyn",
                      "value / value at t = 0", false, false, {},
                      "The 90 %-mass radius and the central density of each star while held "
                      "without drag: small oscillations of the relaxed state, no drift."};

  for (const PolytropeRun& run : settings.stars) {
    const std::string label = index_label(run.index);
    const Stopwatch clock;
    const RelaxedStar& star = context.relaxed_star({run.index, run.particles, {}});
    const analytic::PolytropeProfile profile(unit_polytrope(run.index));
    const double rho_c = profile.star().central_density;

    const PhysicsConfig physics = run_physics(star.physics, context.fault());
    Simulation sim(physics, star.particles, {});
    sim.initialise(true);
    const double density_error = rms_density_error(sim.gas(), profile);
    const Profile binned = binned_density(sim.gas(), 20);
    std::vector<double> analytic_r, analytic_rho, sph_rho;
    for (int k = 0; k <= 100; ++k) {
      analytic_r.push_back(k / 100.0);
      analytic_rho.push_back(profile.density(k / 100.0) / rho_c);
    }
    for (const double rho : binned.density) sph_rho.push_back(rho / rho_c);
    profiles.series.push_back(line(fmt::format("n = {:g} Lane-Emden", run.index), analytic_r,
                                   analytic_rho));
    profiles.series.push_back(
        points(fmt::format("n = {:g}, N = {}", run.index, run.particles), binned.radius, sph_rho));

    std::vector<double> t, radius, centre;
    const DriveOutcome result =
        advance(sim, settings.hold_dynamical_times, 0.25, [&](const Simulation& s) {
          t.push_back(s.time());
          radius.push_back(lagrangian_radius(s.gas(), 0.9));
          centre.push_back(central_density(s.gas()));
          return true;
        });
    const double end = settings.hold_dynamical_times;
    const double r_start = window_mean(t, radius, 0, 2), r_end = window_mean(t, radius, end - 2, end);
    const double c_start = window_mean(t, centre, 0, 2), c_end = window_mean(t, centre, end - 2, end);
    const double radius_drift = std::abs(r_end / r_start - 1);
    const double centre_drift = std::abs(c_end / c_start - 1);
    std::vector<double> radius_ratio, centre_ratio;
    for (std::size_t k = 0; k < t.size(); ++k) {
      radius_ratio.push_back(radius[k] / radius.front());
      centre_ratio.push_back(centre[k] / centre.front());
    }
    drift.series.push_back(line(fmt::format("n = {:g} r_90", run.index), t, radius_ratio));
    drift.series.push_back(line(fmt::format("n = {:g} rho_c", run.index), t, centre_ratio));

    const double seconds = clock.seconds();
    report::Check error_check = make_check(
        {.name = label + "_density_error",
         .metric = fmt::format(
             "rms (rho_SPH - rho_LE(m)) / rho_c after relaxation, n = {:g}, N = {} "
             "({:.1f} t_dyn, {} steps, E_kin/|E_pot| = {:.1e})",
             run.index, run.particles, star.dynamical_times, star.steps, star.kinetic_ratio),
         .value = density_error,
         .comparison = report::Comparison::at_most,
         .tolerance = density_error_tolerance(run.index, run.particles),
         .reason = density_error_reason(run.index),
         .seconds = seconds,
         .noise = 0.1});
    error_check.plot_data = {points("SPH", binned.radius, sph_rho)};
    c.checks.push_back(std::move(error_check));
    // A relaxed star's particles, placed on a stretched lattice, go on rearranging while it is
    // held, and move its shells by a fraction of the particle spacing, which scales as N^(-1/3)
    // (n = 1.5, r_90 over 20 t_dyn: 1.0-1.1 % at N = 3000 with either kernel pair and relaxed
    // to E_kin/|E_pot| < 1e-5 as well, 0.12 % at 1e4; n = 1 at 1e4: 0.6 %); a real drift (an
    // energy leak, an unstable equilibrium) grows with the time held, not with the spacing.
    const double drift_bound = 0.01 * std::cbrt(10000.0 / static_cast<double>(run.particles));
    c.checks.push_back(make_check(
        {.name = label + "_radius_drift",
         .metric = fmt::format(
             "|r_90 (last 2 t_dyn) / r_90 (first 2 t_dyn) - 1| over {:g} t_dyn, n = {:g}", end,
             run.index),
         .value = radius_drift,
         .comparison = report::Comparison::at_most,
         .tolerance = drift_bound,
         .reason = "the held star's particles rearrange from the stretched lattice and move its "
                   "shells by "
                   "a fraction of the particle spacing, ~ N^(-1/3): 1 % at N = 1e4 scaled as "
                   "(1e4/N)^(1/3) "
                   "(measured: n = 1 0.6 % and n = 1.5 0.12 % at 1e4, n = 1.5 1.0-1.1 % at 3000); "
                   "a leak or "
                   "an instability grows with the time held instead",
         .noise = 0.5}));
    c.checks.push_back(make_check(
        {.name = label + "_central_density_drift",
         .metric = fmt::format(
             "|rho_c (last 2 t_dyn) / rho_c (first 2 t_dyn) - 1| over {:g} t_dyn, n = {:g}", end,
             run.index),
         .value = centre_drift,
         .comparison = report::Comparison::at_most,
         .tolerance = 0.03,
         .reason = "rho_c ~ r^-3 triples a 1 % movement of the shells, and 2 % of the mass (>= 8 "
                   "particles) in the mean adds about 1 % of noise",
         .noise = 0.5}));
    context.record(conservation_record(
        c.name, fmt::format("{}_N{}", label, run.particles),
        fmt::format("n = {:g} star, N = {}, held {:g} t_dyn", run.index, run.particles, end),
        physics, result));
  }
  c.charts = {profiles, drift};
  return c;
}

}  // namespace sphlab::validation
