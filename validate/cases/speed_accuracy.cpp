// Speed against accuracy: for the polytrope, Jeans (cold collapse) and Roche
// cases, the accuracy metric against wall time over particle number, with the fitted
// convergence order; and against the method knobs: kernel, Courant number, gravity accuracy,
// global against block time steps.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "sim/gravity/gravity.hpp"
#include "sim/ic/distributions.hpp"
#include "sim/tree/octree.hpp"
#include "validate/cases/cases.hpp"
#include "validate/cases/checks.hpp"
#include "validate/cases/drive.hpp"
#include "validate/cases/measures.hpp"
#include "validate/cases/stars.hpp"

namespace sphlab::validation {

namespace {

// A chart of accuracy against wall time, one point set per method.
report::Chart cost_chart(std::string title, std::string y_label, std::string caption) {
  return {std::move(title), "wall time (s)", std::move(y_label), true, true, {},
          std::move(caption)};
}

}  // namespace

report::Case speed_accuracy_polytrope(Context& context) {
  report::Case c;
  c.name = "speed_accuracy_polytrope";
  c.description =
      "The n = 1 star relaxed at N = 500 ... 10^4 with the thesis's kernel pair (poly6 density, "
      "spiky pressure gradient) and with the M4 cubic spline for both: the rms density error "
      "against Lane-Emden (polytrope_equilibrium's measure) against the build's wall time, and "
      "its convergence order in N.";
  const std::vector<std::size_t> sizes = {500, 1000, 2000, 4000, 10000};
  const std::vector<std::pair<std::string, kernels::KernelSelection>> pairs = {
      {"poly6/spiky (thesis)", {}},
      {"cubic spline", {kernels::KernelName::cubic_spline, kernels::KernelName::cubic_spline}}};
  report::Chart by_time = cost_chart(
      "Polytrope n = 1: density error against cost", "rms (rho - rho_LE) / rho_c",
      "Each point a star of N = 500 ... 10^4; the thesis's kernel pair levels off near 0.025, "
      "the cubic spline keeps converging.");
  report::Chart by_n{"Polytrope n = 1: density error against N", "N", "rms (rho - rho_LE) / rho_c",
                     true, true, {},
                     "The fitted slope is the convergence order in N (h ~ N^(-1/3))."};
  const analytic::PolytropeProfile profile(unit_polytrope(1.0));
  for (const auto& [label, kernels] : pairs) {
    std::vector<double> n, seconds, errors;
    for (const std::size_t size : sizes) {
      const RelaxedStar& star = context.relaxed_star({1.0, size, kernels});
      Simulation sim(star.physics, star.particles, {});
      sim.initialise(true);
      n.push_back(static_cast<double>(size));
      seconds.push_back(star.seconds);
      errors.push_back(rms_density_error(sim.gas(), profile));
    }
    const double order = log_log_slope(n, errors);
    by_time.series.push_back(points(label, seconds, errors));
    by_n.series.push_back(points(fmt::format("{} (slope {:.2f})", label, order), n, errors));
    const bool spline = kernels.density == kernels::KernelName::cubic_spline;
    if (spline)
      c.checks.push_back(make_check({.name = "cubic_spline_N10000",
                                     .metric = "rms density error at N = 10^4, cubic spline",
                                     .value = errors.back(),
                                     .comparison = report::Comparison::at_most,
                                     .tolerance = 0.02,
                                     .reason = "the accuracy wanted of n = 1 at N = 10^4: half of Phantom's 0.04 at N = 1000",
                                     .seconds = seconds.back(),
                                     .noise = 0.1}));
    c.checks.push_back(make_check(
        {.name = spline ? "cubic_spline_order" : "thesis_pair_order",
         .metric = fmt::format("d log(error) / d log N, {}", label),
         .value = order,
         .comparison = report::Comparison::at_most,
         .tolerance = spline ? -0.2 : 0.1,
         .reason = spline
                       ? "smoothing errors fall as h^2 ~ N^(-2/3) at best; relaxation noise leaves "
                         "less, but a converging method must fall at least as N^(-0.2)"
                       : "the thesis's pair stops converging (spiky's 3.7 % gradient deficit, "
                         "kernel_consistency): it must at least not get worse with N",
         .verdict = fmt::format("Fitted order {:.2f} in N for {}.", order, label),
         .noise = 0.3}));
  }
  c.charts = {by_time, by_n};
  return c;
}

report::Case speed_accuracy_jeans(Context& context) {
  report::Case c;
  c.name = "speed_accuracy_jeans";
  c.description =
      "The cold collapse of jeans_cold_collapse at N = 500 ... 8000 with direct summation, and "
      "at N = 4000 with each gravity method and accuracy (fmm theta 0.25 - 0.7, Barnes-Hut "
      "theta 0.5 - 1.0): the error of the collapse time |t_c / t_ff - 1| and of the radius curve "
      "against wall time.";
  report::Chart by_time = cost_chart(
      "Cold collapse: accuracy against cost", "error",
      "Direct summation over N, and the tree methods at N = 4000: the collapse time is set by "
      "the mean density and is right to about 2 % at any N; the curve error shrinks with N.");
  std::vector<double> n, seconds, time_errors, curve_errors;
  for (const std::size_t size : {500, 1000, 2000, 4000, 8000}) {
    ColdCollapseSettings s;
    s.particles = size;
    const ColdCollapseResult r = cold_collapse(context, s, nullptr, false);
    n.push_back(static_cast<double>(size));
    seconds.push_back(r.seconds);
    time_errors.push_back(std::abs(r.collapse_time - 1));
    curve_errors.push_back(r.curve_error);
  }
  by_time.series.push_back(points("direct: |t_c/t_ff - 1|", seconds, time_errors));
  by_time.series.push_back(points("direct: radius-curve rms", seconds, curve_errors));
  const std::vector<std::pair<std::string, gravity::Method>> methods = {
      {"fmm 0.25", gravity::FmmSettings{0.25}}, {"fmm 0.35", gravity::FmmSettings{0.35}},
      {"fmm 0.5", gravity::FmmSettings{0.5}},   {"fmm 0.7", gravity::FmmSettings{0.7}},
      {"barnes-hut 0.5", gravity::BarnesHutSettings{0.5}},
      {"barnes-hut 1.0", gravity::BarnesHutSettings{1.0}}};
  std::vector<double> m_seconds, m_errors;
  double worst = 0;
  for (const auto& [label, method] : methods) {
    ColdCollapseSettings s;
    s.particles = 4000;
    PhysicsConfig physics = cold_collapse_physics(s);
    physics.gravity.method = method;
    const ColdCollapseResult r = cold_collapse(context, s, &physics, false);
    by_time.series.push_back(points(label, {r.seconds}, {std::abs(r.collapse_time - 1)}));
    worst = std::max(worst, std::abs(r.collapse_time - 1));
  }
  const double order = log_log_slope(n, curve_errors);
  c.checks.push_back(
      make_check({.name = "collapse_time_all_methods",
                  .metric = "largest |t_c / t_ff - 1| over the gravity methods, N = 4000",
                  .value = worst,
                  .comparison = report::Comparison::at_most,
                  .tolerance = 0.05,
                  .reason = "a collapse time within 5 %: a force error of 1e-2 (Barnes-Hut at "
                            "theta 1) changes the collapse time by about half of it",
                  .noise = 0.3}));
  c.checks.push_back(make_check(
      {.name = "curve_order",
       .metric = "d log(radius-curve error) / d log N, direct summation",
       .value = order,
       .comparison = report::Comparison::at_most,
       .tolerance = 0.1,
       .reason = "discreteness of the sphere's edge shrinks with N; the curve error must not grow",
       .verdict = fmt::format("Fitted order {:.2f} in N.", order),
       .noise = 0.5}));
  c.charts = {by_time, {"Cold collapse: radius-curve error against N", "N",
                        "rms |R_90/R_90(0) - analytic|", true, true,
                        {points(fmt::format("direct (slope {:.2f})", order), n, curve_errors)},
                        "The homologous solution is matched better as N grows."}};
  return c;
}

report::Case speed_accuracy_roche(Context& context) {
  report::Case c;
  c.name = "speed_accuracy_roche";
  c.description =
      "The Roche critical distance by three bisection steps in [0.8, 1.0] d_Roche for moons of "
      "N = 250 ... 2000 (roche_breakup's set-up, 1.5 orbits): the change from the largest N "
      "against wall time.";
  RocheSettings s;
  s.orbits = 1.5;
  s.bisection_steps = 3;
  std::vector<double> n, seconds, critical;
  for (const std::size_t size : {250, 500, 1000, 2000}) {
    s.particles = size;
    const RocheBisection b = roche_bisection(context, s, 0.8, 1.0);
    n.push_back(static_cast<double>(size));
    seconds.push_back(b.seconds);
    critical.push_back(b.critical());
  }
  std::vector<double> change;
  for (const double d : critical) change.push_back(std::max(std::abs(d - critical.back()), 1e-3));
  c.checks.push_back(make_check(
      {.name = "critical_distance_spread",
       .metric = "largest |d_crit(N) - d_crit(2000)| / d_Roche over N >= 500",
       .value = *std::max_element(change.begin() + 1, change.end() - 1),
       .comparison = report::Comparison::at_most,
       .tolerance = 0.075,
       .reason =
           "three bisection steps in [0.8, 1] resolve 0.025; the critical distance should not move "
           "by more than three brackets once the moon has 500 particles",
       .noise = 0.5}));
  c.charts = {{"Roche critical distance against cost", "wall time (s)", "d_crit / d_Roche",
               true, false, {points("N = 250, 500, 1000, 2000", seconds, critical)},
               "Each point a bisection at one N; the critical distance settles as the moon's "
               "surface is resolved."},
              {"Roche critical distance against N", "N", "d_crit / d_Roche", true, false,
               {points("bisection", n, critical)},
               "The change with N is the resolution error of the Roche case."}};
  return c;
}

report::Case speed_accuracy_gravity(Context& /*context*/) {
  report::Case c;
  c.name = "speed_accuracy_gravity";
  c.description =
      "One gravity evaluation of a Plummer sphere of 2 x 10^4 particles (softening 0.01) with "
      "Barnes-Hut (theta 0.3 - 1.0, quadrupole) and the fmm cell-cell method (theta 0.25 - 0.7) "
      "against direct summation: the rms relative force error against wall time per evaluation "
      "(tree build included), as sim/gravity/make_charts.py charts at larger N.";
  const Particles set = ic::plummer_sphere(20000, 1);
  const std::size_t n = set.size();
  tree::Octree tree;
  const auto order = tree.build(set.position, PhysicsConfig{}.leaf_size);
  std::vector<Vec3> position(n);
  std::vector<double> mass(n), potential(n);
  for (std::size_t k = 0; k < n; ++k) {
    position[k] = set.position[order[k]];
    mass[k] = set.mass[order[k]];
  }
  gravity::Workspace workspace;
  auto evaluate = [&](const gravity::Method& method, double& seconds) {
    std::vector<Vec3> acceleration(n, Vec3::Zero());
    const Stopwatch clock;
    gravity::self_gravity(method, tree, position, mass, 0.01, 1.0, acceleration, potential,
                          workspace);
    seconds = clock.seconds();
    return acceleration;
  };
  double direct_seconds = 0;
  const std::vector<Vec3> reference = evaluate(gravity::DirectSettings{}, direct_seconds);
  auto rms_error = [&](const std::vector<Vec3>& a) {
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i)
      sum += (a[i] - reference[i]).squaredNorm() / reference[i].squaredNorm();
    return std::sqrt(sum / static_cast<double>(n));
  };
  report::Chart chart = cost_chart(
      "Gravity: force error against cost (Plummer sphere, N = 2e4)",
      "rms relative force error",
      fmt::format("Lower left is better; direct summation takes {:.3g} s. At equal error the "
                  "cell-cell method is the cheaper.",
                  direct_seconds));
  double fmm_default_error = 0;
  for (const bool fmm : {false, true}) {
    std::vector<double> seconds, errors;
    const double fmm_default = gravity::FmmSettings{}.theta;
    for (const double theta : fmm ? std::vector<double>{0.25, fmm_default, 0.5, 0.7}
                                  : std::vector<double>{0.3, 0.5, 0.7, 1.0}) {
      const gravity::Method method = fmm ? gravity::Method{gravity::FmmSettings{theta}}
                                         : gravity::Method{gravity::BarnesHutSettings{theta}};
      double t = 0;
      evaluate(method, t);  // warm-up: the workspace's first allocation
      const std::vector<Vec3> a = evaluate(method, t);
      seconds.push_back(t);
      errors.push_back(rms_error(a));
      if (fmm && theta == fmm_default) fmm_default_error = errors.back();
    }
    chart.series.push_back(points(fmm ? "fmm (theta 0.25 - 0.7)" : "barnes-hut (theta 0.3 - 1)",
                                  seconds, errors));
  }
  c.checks.push_back(
      make_check({.name = "fmm_default_error",
                  .metric = fmt::format("rms relative force error, fmm at its default theta {}",
                                        gravity::FmmSettings{}.theta),
                  .value = fmm_default_error,
                  .comparison = report::Comparison::at_most,
                  .tolerance = 3e-3,
                  .reason = "sim/gravity/README.md measures 1.3e-3 at 10^6 particles; the error "
                            "grows slowly towards "
                            "small N, where cells hold fewer particles",
                  .noise = 0.3}));
  c.charts = {chart};
  return c;
}

report::Case speed_accuracy_time_steps(Context& context) {
  report::Case c;
  c.name = "speed_accuracy_time_steps";
  c.description =
      "The cold collapse (N = 2000, direct gravity) with each integrator: Beeman with global "
      "steps (thesis eq. 60), kick-drift-kick leapfrog with global steps, and leapfrog with "
      "block (individual, power-of-two) steps and the Saitoh-Makino limiter (thesis §7.2.4), "
      "each at Courant numbers C_0 = 0.05 ... 0.4: the energy error and the collapse-time error "
      "against wall time, and the order of the energy error in C_0. A uniform sphere falls "
      "together, its particles' step limits differ little, and the blocks save little here: "
      "the case checks that they keep leapfrog's order and accuracy (the giant impact and the "
      "star-forming collapse, sim/timestep/README.md, are where they pay).";
  struct Measured {
    std::vector<double> courants, seconds, energy, timing;
  };
  auto measure = [&](const Integrator& integrator, const std::vector<double>& courants) {
    Measured m;
    for (const double courant : courants) {
      ColdCollapseSettings s;
      s.particles = 2000;
      s.courant = courant;
      PhysicsConfig physics = cold_collapse_physics(s);
      physics.integrator = integrator;
      Context scratch(context.options());  // its conservation records stay out of the report
      const ColdCollapseResult r = cold_collapse(scratch, s, &physics, true);
      const ConservationRecord& record = scratch.ledger().back();
      m.courants.push_back(courant);
      m.seconds.push_back(r.seconds);
      m.energy.push_back(std::max(record.energy_error, 1e-12));
      m.timing.push_back(std::max(std::abs(r.collapse_time - 1), 1e-6));
    }
    return m;
  };
  const std::vector<double> leapfrog_courants{0.05, 0.1, 0.2, 0.4};
  const Measured beeman = measure(BeemanIntegrator{}, {0.05, 0.1, 0.15, 0.2, 0.3, 0.4});
  const Measured leapfrog = measure(LeapfrogIntegrator{false}, leapfrog_courants);
  const Measured block = measure(LeapfrogIntegrator{true}, leapfrog_courants);
  const double order = log_log_slope(beeman.courants, beeman.energy);
  const double block_order = log_log_slope(block.courants, block.energy);
  c.checks.push_back(make_check(
      {.name = "energy_order",
       .metric = "d log(energy error) / d log C_0, Beeman, global steps",
       .value = order,
       .comparison = report::Comparison::at_least,
       .tolerance = 1.5,
       .reason = "Beeman's scheme is second order (thesis eq. 60): the error must fall at least as "
                 "C_0^1.5 (at second order with a margin for the variable step)",
       .verdict = fmt::format("Energy error ~ C_0^{:.2f}.", order),
       .noise = 0.3}));
  // Side by side at C_0 = 0.2: what the blocks cost and save against global leapfrog.
  const double compared_courant = 0.2;
  const auto at = static_cast<std::size_t>(
      std::find(leapfrog_courants.begin(), leapfrog_courants.end(), compared_courant) -
      leapfrog_courants.begin());
  c.checks.push_back(make_check(
      {.name = "block_steps_energy_order",
       .metric = "d log(energy error) / d log C_0, leapfrog with block steps",
       .value = block_order,
       .comparison = report::Comparison::at_least,
       .tolerance = 1.5,
       .reason =
           "kick-drift-kick leapfrog is second order, and a block scheme that synchronises its "
           "kicks keeps that order (each bin is a leapfrog of its own step); a particle kicked "
           "with a stale partner or a missed wake-up shows as first order",
       .verdict =
           fmt::format("Energy error ~ C_0^{:.2f}; at C_0 = {:g} the blocks take {:.2f} of global "
                       "leapfrog's wall time at {:.2g} of its energy error.",
                       block_order, compared_courant, block.seconds[at] / leapfrog.seconds[at],
                       block.energy[at] / leapfrog.energy[at]),
       .noise = 0.3}));
  report::Chart chart =
      cost_chart("Time steps: accuracy against cost (cold collapse, N = 2000)", "error",
                 "Each point one Courant number (0.05 left ... 0.4 right): "
                 "halving C_0 doubles the cost and cuts the energy error by "
                 "four to eight, whichever integrator.");
  chart.series = {points("Beeman global: energy error", beeman.seconds, beeman.energy),
                  points("leapfrog global: energy error", leapfrog.seconds, leapfrog.energy),
                  points("leapfrog block: energy error", block.seconds, block.energy),
                  points("Beeman global: |t_c/t_ff - 1|", beeman.seconds, beeman.timing),
                  points("leapfrog block: |t_c/t_ff - 1|", block.seconds, block.timing)};
  const double leapfrog_order = log_log_slope(leapfrog.courants, leapfrog.energy);
  c.charts = {
      chart,
      {"Energy error against Courant number",
       "C_0",
       "relative energy error",
       true,
       true,
       {points(fmt::format("Beeman global (slope {:.2f})", order), beeman.courants, beeman.energy),
        points(fmt::format("leapfrog global (slope {:.2f})", leapfrog_order), leapfrog.courants,
               leapfrog.energy),
        points(fmt::format("leapfrog block (slope {:.2f})", block_order), block.courants,
               block.energy)},
       "The slope is the integrator's order in the step."}};
  return c;
}

}  // namespace sphlab::validation
