// Evrard's (1988) adiabatic collapse: SPH with self-gravity against the project's own 1D
// spherically symmetric Lagrangian solution (sim/analytic/lagrangian_1d.hpp), by the kinetic,
// thermal and potential energy curves to t = 3 and by energy conservation, for every method of
// compared_hydro_methods() at several resolutions.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/analytic/lagrangian_1d.hpp"
#include "sim/ic/sphere.hpp"
#include "validate/cases/cases.hpp"
#include "validate/cases/checks.hpp"
#include "validate/cases/conservation.hpp"
#include "validate/cases/drive.hpp"
#include "validate/cases/measures.hpp"
#include "validate/cases/stars.hpp"

namespace sphlab::validation {

namespace {

// The paper's set-up, G = M = R = 1: u = 0.05 G M / R, gamma = 5/3.
constexpr double evrard_energy = 0.05;
constexpr double evrard_gamma = 5.0 / 3.0;

// Plummer softening in units of the mean initial smoothing length at 57 neighbours,
// R (57 / N)^(1/3): 0.0058 at N = 1000, 0.0027 at 1e4. Plummer's potential differs from the
// point masses' by about pi G eps^2 (ln(2 L / eps) - 1/2) M <rho>_m (L the size of the dense
// region, <rho>_m the mass-weighted density), and at the bounce <rho>_m reaches 32 M / R^3 (the
// 1D solution at t = 1): a tenth of h0 (case_softening, eps = 0.018 at 1e4) would make E_pot
// about 0.08 less deep there, 13 % of |E_0|. At this softening the estimate is 0.4 % of |E_0|
// at 1e4 (2 % at 1000), falling with N like the rest of the resolution error. The pressure,
// not the softening, holds the bounced core up.
constexpr double softening_in_h0 = 0.015;

// The physics of an Evrard run. Why these choices:
//  - fmm gravity (Dehnen 2002, theta_0 default): momentum-conserving like direct summation, but
//    O(N) where the 1e4-particle runs would spend most of their time in an O(N^2) sum; its
//    force error (1e-3) is not a potential's gradient, but it is uncorrelated with the
//    velocities.
//  - the softening above, the same for every method at one N.
//  - global KDK leapfrog at C = 0.3 (the code's default): every particle steps together, so
//    the energy error is the integrator's truncation alone (second order, C^2), which is what
//    this case measures; block steps would save force evaluations (the core's steps are
//    shorter than the envelope's) but add the error of particles changing bins in the shock.
PhysicsConfig evrard_physics(const EvrardSettings& settings, const HydroMethod& method,
                             std::size_t particles, Fault fault) {
  PhysicsConfig physics;
  physics.hydro = method.hydro;
  physics.eos = eos::IdealGas{evrard_gamma};
  physics.gravity.G = fault == Fault::strong_gravity ? 1.2 * unit_G : unit_G;
  physics.gravity.method = gravity::FmmSettings{};
  physics.gravity.softening = softening_in_h0 * mean_initial_smoothing(particles);
  physics.integrator = LeapfrogIntegrator{};
  physics.timestep.courant = settings.courant;
  return run_physics(physics, fault);
}

// Evrard's sphere: an fcc lattice stretched radially, r -> R (r / R)^(3/2), so that the
// uniform density becomes rho = M / (2 pi R^2 r); at rest, never relaxed (it starts out of
// equilibrium), u = 0.05 G M / R everywhere.
Particles evrard_sphere(std::size_t particles, double neighbours, Fault fault) {
  ic::SphereSpec spec;
  spec.particles = particles;
  spec.power_law_index = 1.0;
  spec.target_neighbours = neighbours;
  Particles gas = ic::lattice_sphere(spec);
  const double u = (fault == Fault::weak_pressure ? 0.8 : 1.0) * evrard_energy;
  std::fill(gas.internal_energy.begin(), gas.internal_energy.end(), u);
  return gas;
}

// The same kernels, formulation and conductivity as `method` with alpha fixed at its switch's
// floor (beta scaled with it, as the switch scales it): what the curves are at this resolution
// when the viscosity does nothing but its floor, the yardstick of the switch's band.
HydroMethod at_switch_floor(const HydroMethod& method) {
  HydroMethod fixed = method;
  const hydro::ViscositySwitch& s = method.hydro.viscosity_switch;
  fixed.name = method.name + "_floor";
  fixed.label = fmt::format("{}, alpha fixed at {:g}", method.label, s.alpha_min);
  fixed.hydro.viscosity_switch = {};
  fixed.hydro.viscosity.alpha = s.alpha_min;
  fixed.hydro.viscosity.beta = method.hydro.viscosity.beta * s.alpha_min / s.alpha_max;
  return fixed;
}

std::vector<double> sample_times(const EvrardSettings& settings) {
  std::vector<double> times;
  const int samples = static_cast<int>(std::lround(settings.end_time / settings.sample_interval));
  for (int k = 0; k <= samples; ++k) times.push_back(k * settings.sample_interval);
  return times;
}

// rms over the sample times of |E_x - E_x,ref|, over |E_0| of the reference.
double rms_deviation(const std::vector<double>& sph, const std::vector<double>& reference,
                     double scale) {
  double sum = 0;
  for (std::size_t k = 0; k < sph.size(); ++k) sum += std::pow(sph[k] - reference[k], 2);
  return std::sqrt(sum / static_cast<double>(sph.size())) / scale;
}

double largest_deviation(const std::vector<double>& sph, const std::vector<double>& reference,
                         double scale) {
  double most = 0;
  for (std::size_t k = 0; k < sph.size(); ++k)
    most = std::max(most, std::abs(sph[k] - reference[k]));
  return most / scale;
}

}  // namespace

EvrardSettings evrard_settings(Tier tier) {
  EvrardSettings s;
  s.methods = compared_hydro_methods();
  if (tier == Tier::quick) {
    s.methods = {thesis_hydro_method(), modern_hydro_method()};
    s.resolutions = {1000};
    s.reference_shells = 400;
  } else {
    s.resolutions = {1000, 3000, 10000};
    s.reference_shells = 1000;
  }
  return s;
}

EvrardReference evrard_reference(const EvrardSettings& settings) {
  const Stopwatch clock;
  const std::vector<double> times = sample_times(settings);
  // First order in the shell width (tests/validate/test_lagrangian_1d.cpp), so 2 E(N) - E(N/2)
  // removes the leading error; the same from N/2 and N/4 tells what is left.
  const std::size_t n = settings.reference_shells;
  const analytic::EnergyCurves fine = analytic::evrard_energy_curves(n, times);
  const analytic::EnergyCurves half = analytic::evrard_energy_curves(n / 2, times);
  const analytic::EnergyCurves quarter = analytic::evrard_energy_curves(n / 4, times);
  EvrardReference r;
  r.shells = n;
  r.time = times;
  const auto extrapolate = [](const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<double> out(a.size());
    for (std::size_t k = 0; k < a.size(); ++k) out[k] = 2 * a[k] - b[k];
    return out;
  };
  r.kinetic = extrapolate(fine.kinetic, half.kinetic);
  r.thermal = extrapolate(fine.thermal, half.thermal);
  r.potential = extrapolate(fine.potential, half.potential);
  const std::vector<double> coarse_kinetic = extrapolate(half.kinetic, quarter.kinetic),
                            coarse_thermal = extrapolate(half.thermal, quarter.thermal),
                            coarse_potential = extrapolate(half.potential, quarter.potential);
  r.initial_energy = r.kinetic.front() + r.thermal.front() + r.potential.front();
  const double scale = std::abs(r.initial_energy);
  for (std::size_t k = 0; k < times.size(); ++k) {
    r.uncertainty = std::max({r.uncertainty, std::abs(r.kinetic[k] - coarse_kinetic[k]) / scale,
                              std::abs(r.thermal[k] - coarse_thermal[k]) / scale,
                              std::abs(r.potential[k] - coarse_potential[k]) / scale});
    r.first_order_error =
        std::max({r.first_order_error, std::abs(fine.kinetic[k] - half.kinetic[k]) / scale,
                  std::abs(fine.thermal[k] - half.thermal[k]) / scale,
                  std::abs(fine.potential[k] - half.potential[k]) / scale});
    const double total = fine.kinetic[k] + fine.thermal[k] + fine.potential[k];
    const double start = fine.kinetic[0] + fine.thermal[0] + fine.potential[0];
    r.energy_error = std::max(r.energy_error, std::abs(total - start) / std::abs(start));
  }
  r.steps = fine.steps;
  r.seconds = clock.seconds();
  return r;
}

EvrardRun evrard_run(Context& context, const EvrardSettings& settings, const HydroMethod& method,
                     std::size_t particles, const EvrardReference& reference, bool record) {
  const Stopwatch clock;
  const PhysicsConfig physics = evrard_physics(settings, method, particles, context.fault());
  Simulation sim(
      physics, evrard_sphere(particles, method.hydro.smoothing.target_neighbours, context.fault()),
      {});
  sim.initialise(true);
  EvrardRun run;
  run.method = method.name;
  run.particles = sim.gas().size();
  const DriveOutcome result =
      advance(sim, settings.end_time, settings.sample_interval, [&](const Simulation& s) {
        const Diagnostics d = s.diagnostics();
        run.t.push_back(s.time());
        run.kinetic.push_back(d.kinetic_energy);
        run.thermal.push_back(d.internal_energy);
        run.potential.push_back(d.potential_energy);
        return true;
      });
  run.steps = result.steps;
  run.reached_end = result.stable() && run.t.size() == reference.time.size();
  const double e0 = run.kinetic.front() + run.thermal.front() + run.potential.front();
  for (std::size_t k = 0; k < run.t.size(); ++k)
    run.energy_error_curve.push_back((run.kinetic[k] + run.thermal[k] + run.potential[k] - e0) /
                                     std::abs(e0));
  run.energy_error = std::abs(run.energy_error_curve.back());
  if (run.reached_end) {
    const double scale = std::abs(reference.initial_energy);
    run.kinetic_deviation = rms_deviation(run.kinetic, reference.kinetic, scale);
    run.thermal_deviation = rms_deviation(run.thermal, reference.thermal, scale);
    run.potential_deviation = rms_deviation(run.potential, reference.potential, scale);
    run.largest_deviation =
        std::max({largest_deviation(run.kinetic, reference.kinetic, scale),
                  largest_deviation(run.thermal, reference.thermal, scale),
                  largest_deviation(run.potential, reference.potential, scale)});
  } else {
    run.kinetic_deviation = run.thermal_deviation = run.potential_deviation =
        run.largest_deviation = report::not_a_number;
  }
  run.seconds = clock.seconds();
  if (record)
    context.record(conservation_record("evrard_collapse",
                                       fmt::format("{}_N{}", method.name, particles),
                                       fmt::format("Evrard collapse, {}, N = {}, to t = {:.3g}",
                                                   method.label, run.particles, sim.time()),
                                       physics, result));
  return run;
}

namespace {

std::string resolutions_words(const std::vector<EvrardRun>& runs) {
  std::string words;
  for (const EvrardRun& r : runs)
    words += fmt::format("{}N = {}: {:.4f} ({:.0f} s)", words.empty() ? "" : ", ", r.particles,
                         r.deviation(), r.seconds);
  return words;
}

}  // namespace

report::Case evrard_case(Context& context, const EvrardSettings& settings) {
  report::Case c;
  c.name = "evrard_collapse";
  const EvrardReference reference = evrard_reference(settings);
  c.description = fmt::format(
      "Evrard's (1988) collapse: a gas sphere G = M = R = 1 with rho = 1 / (2 pi r) inside R, at "
      "rest, u = 0.05 G M / R, gamma = 5/3, falls in, a shock forms at its centre near t = 0.7, "
      "bounces and "
      "settles into a hot core by t = 3 (units (R^3 / G M)^(1/2)). SPH with self-gravity "
      "(fmm, Plummer softening 0.015 R (57 / N)^(1/3), small enough that the softened "
      "potential energy at the bounce is within 2 % of |E_0| of the point masses' at N = 1000 "
      "and 0.4 % at 1e4, global KDK "
      "leapfrog at C = {:g}) from an fcc lattice stretched radially (r -> r^(3/2)), not "
      "relaxed. The reference: the project's 1D spherically symmetric Lagrangian hydro solver "
      "with self-gravity (sim/analytic/lagrangian_1d.hpp: equal-mass shells, von Neumann-"
      "Richtmyer viscosity, an energy-conserving staggered midpoint step), at {} and {} shells, "
      "Richardson-extrapolated (first order in the shell width): 2 E({}) - E({}); the same "
      "extrapolation from {} and {} shells differs from it by at most {:.1e} of |E_0| (its "
      "uncertainty), the 1D energy is conserved to {:.1e} ({} steps, {:.1f} s). Curve "
      "deviation: the rms over t = 0, {:g}, ..., {:g} of |E_x,SPH - E_x,1D| over |E_0| = {:.4f}, "
      "for x = kinetic, thermal, potential; energy error |E(t) - E(0)| / |E(0)| of the SPH run.",
      settings.courant, reference.shells, reference.shells / 2, reference.shells,
      reference.shells / 2, reference.shells / 2, reference.shells / 4, reference.uncertainty,
      reference.energy_error, reference.steps, reference.seconds, settings.sample_interval,
      settings.end_time, std::abs(reference.initial_energy));

  c.checks.push_back(make_check(
      {.name = "reference_energy",
       .metric = "1D reference: largest |E(t) - E(0)| / |E(0)| to t = 3",
       .value = reference.energy_error,
       .tolerance = 1e-7,
       .reason = "the discrete-gradient step conserves energy to its iteration tolerance "
                 "(1e-8 of the velocities per step): a leak in the solver fails",
       .noise = 1.0}));

  // One chart per energy: the 1D line and every method's points at the finest N.
  struct Curve {
    const char* what;
    const std::vector<double> EvrardRun::*sph;
    const std::vector<double>& exact;
  };
  const Curve kinds[] = {{"kinetic", &EvrardRun::kinetic, reference.kinetic},
                         {"thermal", &EvrardRun::thermal, reference.thermal},
                         {"potential", &EvrardRun::potential, reference.potential}};
  std::vector<report::Chart> curves;
  for (const Curve& kind : kinds) {
    curves.push_back({fmt::format("Evrard collapse: {} energy against the 1D solution", kind.what),
                      "t / (R^3 / G M)^(1/2)",
                      fmt::format("E_{} / (G M^2 / R)", kind.what),
                      false,
                      false,
                      {line(fmt::format("1D Lagrangian, {} shells extrapolated", reference.shells),
                            reference.time, kind.exact)},
                      ""});
  }
  report::Chart energy_chart{"Evrard collapse: energy conservation",
                             "t / (R^3 / G M)^(1/2)",
                             "(E(t) - E(0)) / |E(0)|",
                             false,
                             false,
                             {},
                             "The total energy's change at the finest resolution of each method: "
                             "it moves when the shock forms (t = 0.8 to 1.2), where the steps "
                             "are shortest and the viscosity heats."};
  report::Chart convergence{"Evrard collapse: curve deviation against resolution",
                            "N",
                            "rms |E_x - E_x,1D| / |E_0|, worst of the three curves",
                            true,
                            true,
                            {},
                            ""};
  report::Chart cost{
      "Evrard collapse: accuracy against cost",
      "wall time (s)",
      "rms |E_x - E_x,1D| / |E_0|, worst of the three curves",
      true,
      true,
      {},
      "Each point one run (N = " + fmt::format("{}", fmt::join(settings.resolutions, ", ")) +
          "), one colour per method: further down is more accurate, further "
          "left cheaper."};
  std::string convergence_caption;
  double closest_deviation = std::numeric_limits<double>::infinity();
  for (const HydroMethod& method : settings.methods) {
    std::vector<EvrardRun> runs;
    for (const std::size_t n : settings.resolutions)
      runs.push_back(evrard_run(context, settings, method, n, reference, true));
    const EvrardRun& finest = runs.back();
    const EvrardRun& coarsest = runs.front();
    if (finest.reached_end) closest_deviation = std::min(closest_deviation, finest.deviation());
    std::vector<double> n_axis, deviation, seconds;
    for (const EvrardRun& r : runs) {
      n_axis.push_back(static_cast<double>(r.particles));
      deviation.push_back(r.deviation());
      seconds.push_back(r.seconds);
    }
    convergence.series.push_back(points(method.label, n_axis, deviation));
    cost.series.push_back(points(method.label, seconds, deviation));
    energy_chart.series.push_back(points(fmt::format("{}, N = {}", method.label, finest.particles),
                                         finest.t, finest.energy_error_curve));
    for (std::size_t k = 0; k < curves.size(); ++k)
      curves[k].series.push_back(points(fmt::format("{}, N = {}", method.label, finest.particles),
                                        finest.t, finest.*kinds[k].sph));

    // Energy conservation at t = 3: the target for the modern combination, reported for
    // the others against the bound of a leak.
    // The target holds at the full run's resolution: at N = 1000 the modern combination's 200
    // neighbours span a fifth of the mass (measured 4.0e-3 there, 5.2e-4 at 3000, 1.0e-4 at
    // 1e4), so below 1e4 it is held to the conservation bound like the others.
    const bool target = method.name == modern_hydro_method().name && finest.particles >= 10000;
    c.checks.push_back(make_check(
        {.name = fmt::format("{}_energy_N{}", method.name, finest.particles),
         .metric =
             fmt::format("|E(3) - E(0)| / |E(0)|, {}, N = {}", method.label, finest.particles),
         .value = finest.reached_end ? finest.energy_error : report::not_a_number,
         .tolerance = target ? 1e-3 : 5e-3,
         .reason = target ? "issue 17's target for the modern combination (1e-3 of |E_0| at "
                            "t = 3, at the full run's resolution); KDK leapfrog at C = 0.3 is "
                            "second order and the SPH and fmm forces are pairwise, so what is "
                            "left is the truncation in the shock"
                          : "reported against the conservation bound of a second-order "
                            "integrator at C = 0.3 (5e-3, the conservation case's): a leak of "
                            "a per cent fails; the modern combination's 1e-3 target applies "
                            "from N = 1e4 (at 1000 its 200 neighbours span a fifth of the mass)",
         .verdict = fmt::format(
             "{}: energy error {:.1e} at t = 3 with N = {} ({} steps, {:.0f} s){}.", method.label,
             finest.energy_error, finest.particles, finest.steps, finest.seconds,
             runs.size() > 1
                 ? fmt::format("; at N = {}: {:.1e}", coarsest.particles, coarsest.energy_error)
                 : ""),
         .seconds = finest.seconds,
         .noise = 0.5}));
    c.checks.back().plot_data = {
        points(method.name + " energy error", finest.t, finest.energy_error_curve)};

    // The curves against the 1D solution within the band: the target of the methods with a
    // viscosity switch; a constant alpha (the thesis's) is reported.
    // A switch's band: its floor's curves at the same N, from the same lattice, and a quarter
    // more. SPH's curves here are its resolution's: the kernel spreads the central cusp, the
    // free surface and the shock, and even with no viscosity at all the infall lags (E_kin
    // 0.088 at t = 0.5 with alpha = 0, N = 3000, Wendland C4 at 200 neighbours, against the 1D
    // solution's 0.129). What the switch adds on top is its own dissipation, which the band
    // bounds. It is the target from N = 1e4; at --quick's N = 1000 the kernel spans half the
    // radius, the cold infall converges across it faster than sound can cross it, and every
    // switch measured sits near its cap there (Morris & Monaghan 0.79, Cullen & Dehnen 0.85,
    // constant alpha = 1 0.77, against the floor's 0.58), so the band is reported there.
    const bool switched = method.hydro.viscosity_switch.on();
    const bool band_is_target = switched && finest.particles >= 10000;
    EvrardRun at_floor;
    if (switched)
      at_floor = evrard_run(context, settings, at_switch_floor(method), finest.particles, reference,
                            false);
    const double band = switched && at_floor.reached_end
                            ? settings.band_over_floor * at_floor.deviation()
                            : report::not_a_number;
    if (switched)
      convergence.series.push_back(points(fmt::format("{}, alpha fixed at {:g}", method.label,
                                                      method.hydro.viscosity_switch.alpha_min),
                                          {static_cast<double>(at_floor.particles)},
                                          {at_floor.deviation()}));
    const double peak_kinetic = *std::max_element(finest.kinetic.begin(), finest.kinetic.end());
    const double peak_kinetic_1d =
        *std::max_element(reference.kinetic.begin(), reference.kinetic.end());
    c.checks.push_back(make_check(
        {.name = fmt::format("{}_curves_N{}", method.name, finest.particles),
         .metric = fmt::format("rms deviation of the worst energy curve from the 1D solution "
                               "over |E_0|, {}, N = {}",
                               method.label, finest.particles),
         .value = finest.deviation(),
         .tolerance = band_is_target ? band : 1.0,
         .reason =
             band_is_target
                 ? fmt::format(
                       "the band {:.3f} = {:g} x the curves of the same method with alpha "
                       "fixed at the switch's floor {:g} ({:.3f} at N = {}, {:.0f} s): the "
                       "resolution error is the floor's too, so the switch may add a quarter "
                       "for the shock's own dissipation and no more (constant alpha = 1 more "
                       "than doubles it at N = 1e4); the 1D reference is closer than {:.1e}",
                       band, settings.band_over_floor, method.hydro.viscosity_switch.alpha_min,
                       at_floor.deviation(), at_floor.particles, at_floor.seconds,
                       reference.uncertainty)
             : switched
                 ? fmt::format("reported against the band {:.3f} ({:g} x its floor's {:.3f}), not "
                               "held to it below N = 1e4: with the kernel spanning half the radius "
                               "the cold infall converges across it faster than sound crosses it, "
                               "and every switch measured sits near its cap; the bound fails only "
                               "a run that loses the collapse altogether",
                               band, settings.band_over_floor, at_floor.deviation())
                 : std::string("reported, not a target: a constant alpha acts on every approaching "
                               "pair, and the whole infall converges, so at alpha = 1 it turns the "
                               "collapse's kinetic energy into heat long before any shock (0.50 at "
                               "N = 1e4 against 0.23 at alpha = 0.1, beta = 0.2, measured); the "
                               "bound fails only a run that loses the collapse altogether"),
         .verdict = fmt::format(
             "{}: rms deviation E_kin {:.3f}, E_th {:.3f}, E_pot {:.3f} of |E_0| at N = {} "
             "(largest pointwise {:.2f}); E_kin peaks at {:.3f} against the 1D solution's "
             "{:.3f}{}.",
             method.label, finest.kinetic_deviation, finest.thermal_deviation,
             finest.potential_deviation, finest.particles, finest.largest_deviation, peak_kinetic,
             peak_kinetic_1d,
             switched ? fmt::format("; at the floor's fixed alpha {:.3f}", at_floor.deviation())
                      : std::string(": constant alpha dissipates the infall")),
         .seconds = finest.seconds + at_floor.seconds,
         .noise = 0.2}));
    c.checks.back().plot_data = {points(method.name + " deviation", n_axis, deviation)};

    if (runs.size() >= 3) {
      const double order = log_log_slope(n_axis, deviation);
      c.checks.push_back(make_check(
          {.name = fmt::format("{}_curves_converge", method.name),
           .metric = fmt::format("d log(curve deviation) / d log N, {}, N = {} to {}", method.label,
                                 coarsest.particles, finest.particles),
           .value = order,
           .comparison = report::Comparison::at_most,
           .tolerance = 0.0,
           .reason = "the deviation must fall as the resolution rises; the reference's own "
                     "error is far below the SPH runs', so a floor would be SPH's",
           .verdict = fmt::format("{}: deviation {} (slope {:.2f} in N).", method.label,
                                  resolutions_words(runs), order),
           .noise = 0.3}));
      convergence_caption += fmt::format("{}: slope {:.2f}. ", method.name, order);
    }
  }
  c.checks.insert(
      c.checks.begin(),
      make_check(
          {.name = "reference_uncertainty",
           .metric =
               fmt::format("1D reference: largest change of the Richardson-extrapolated energy "
                           "curves from {} to {} shells, over |E_0|",
                           reference.shells / 2, reference.shells),
           .value = reference.uncertainty,
           .tolerance = 0.1 * closest_deviation,
           .reason = fmt::format(
               "a tenth of the smallest curve deviation of any SPH run here ({:.3f}): the "
               "reference must be ten times closer to the converged solution than what it judges; "
               "the unextrapolated curves at {} shells are {:.1e} from the extrapolation (first "
               "order)",
               closest_deviation, reference.shells, reference.first_order_error),
           .seconds = reference.seconds,
           .noise = 0.2}));
  const auto peak = [](const std::vector<double>& v, bool lowest) {
    const auto at =
        lowest ? std::min_element(v.begin(), v.end()) : std::max_element(v.begin(), v.end());
    return *at;
  };
  curves[0].caption = fmt::format(
      "The 1D solution's kinetic energy peaks as the shock meets the infall (0.45 at t = 0.88, "
      "{:.3f} on these samples) and keeps 0.2 in the unbound envelope; SPH's at N = {} peaks "
      "lower, least with the widest viscous kernel, and keeps little.",
      peak(reference.kinetic, false), settings.resolutions.back());
  curves[1].caption = fmt::format(
      "The thermal energy peaks at the bounce (1.76 at t = 1.07 in the 1D solution, {:.3f} on "
      "these samples); the SPH runs reach a lower peak, later.",
      peak(reference.thermal, false));
  curves[2].caption = fmt::format(
      "The potential energy is deepest at the bounce ({:.3f} on these samples); SPH's softer "
      "bounce leaves it shallower, and its core settles less deep.",
      peak(reference.potential, true));
  convergence.caption =
      convergence_caption.empty()
          ? "One resolution per method (--quick): no slope."
          : "The curve deviation falls with N; fitted slopes: " + convergence_caption;
  c.charts = curves;
  c.charts.insert(c.charts.end(), {energy_chart, convergence, cost});
  return c;
}

}  // namespace sphlab::validation
