// Where methods fail: each study runs a method outside its range on purpose, detects the failure
// with a measure, and states a verdict.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/constants.hpp"
#include "sim/analytic/collapse.hpp"
#include "sim/ic/distributions.hpp"
#include "sim/run/driver.hpp"
#include "validate/cases/cases.hpp"
#include "validate/cases/checks.hpp"
#include "validate/cases/drive.hpp"
#include "validate/cases/measures.hpp"
#include "validate/cases/stars.hpp"

namespace sphlab::validation {

namespace {

using constants::pi;

// The neighbour count of every particle: the others within its support radius h_i (brute force).
std::vector<double> neighbour_counts(const Particles& p) {
  std::vector<double> counts(p.size(), 0.0);
  const auto n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const double h2 = p.smoothing_length[i] * p.smoothing_length[i];
    int count = 0;
    for (std::size_t j = 0; j < p.size(); ++j)
      count += j != static_cast<std::size_t>(i) &&
               (p.position[j] - p.position[i]).squaredNorm() < h2;
    counts[i] = count;
  }
  return counts;
}

double fraction_below(const std::vector<double>& values, double limit) {
  const auto count = std::count_if(values.begin(), values.end(), [&](double v) { return v < limit; });
  return values.empty() ? 0.0 : static_cast<double>(count) / static_cast<double>(values.size());
}

}  // namespace

report::Case failure_courant(Context& context) {
  report::Case c;
  c.name = "failure_courant";
  c.description =
      "The relaxed n = 1 star of polytrope_equilibrium (N = 1000) held for 5 t_dyn with the "
      "Courant number C_0 of all three limiters (thesis §7.2, eq. 55-59) raised step by step. "
      "Each run goes through the program's driver (sim/run/driver.hpp) with the health limits "
      "of `sphlab run`: its blow-up detector stops a run whose state goes non-finite, whose time step collapses, or whose "
      "total energy jumps by more than 10 % of its scale, and says why.";
  const RelaxedStar& star = context.relaxed_star({1.0, 1000, {}});
  const std::vector<double> courants = {0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.5, 2.5, 4.0};
  std::vector<double> tried, energy_errors, stable_flags;
  double largest_stable = 0, first_unstable = report::not_a_number;
  std::string diagnosis;
  const Stopwatch clock;
  for (const double courant : courants) {
    PhysicsConfig physics = run_physics(star.physics, context.fault());
    physics.timestep.courant = courant;
    Simulation sim(physics, star.particles, {});
    sim.initialise(true);
    const DriveOutcome outcome =
        drive(sim, {.start = sim.time(), .interval = 0.25, .end = 5}, HealthLimits{}, {});
    const double error = conservation_errors(outcome.first, outcome.last).energy;
    tried.push_back(courant);
    energy_errors.push_back(std::max(error, 1e-9));
    stable_flags.push_back(outcome.stable() ? 1.0 : 0.0);
    if (outcome.stable()) {
      largest_stable = courant;
    } else {
      first_unstable = courant;
      diagnosis = outcome.diagnosis;
      break;
    }
  }
  c.checks.push_back(make_check(
      {.name = "blow_up_detected",
       .metric = "Courant number at which the blow-up detector stopped the run",
       .value = first_unstable,
       .comparison = report::Comparison::at_least,
       .tolerance = 0.4,
       .reason =
           "the scan must reach an unstable C_0 and the detector must stop it; the code's default "
           "0.3 (thesis §7.2.1) must itself be stable",
       .verdict =
           std::isfinite(first_unstable)
               ? fmt::format("Largest stable C_0 = {:g}; at {:g} the run stopped: {}.",
                             largest_stable, first_unstable, diagnosis)
               : fmt::format("No run up to C_0 = {:g} went unstable, so the detector was not "
                             "exercised.",
                             courants.back()),
       .seconds = clock.seconds(),
       .noise = 0.5}));
  c.charts = {{"Energy error against Courant number", "C_0", "|dE| / E scale over the run",
               false, true,
               {points("runs (last good output)", tried, energy_errors),
                line("detector bound (10 %)", {tried.front(), tried.back()}, {0.1, 0.1})},
               fmt::format("Beeman's energy error grows with the step until the detector stops "
                           "the run; the largest stable C_0 is {:g}.",
                           largest_stable)}};
  return c;
}

report::Case failure_no_viscosity(Context& context) {
  report::Case c;
  c.name = "failure_no_viscosity";
  c.description =
      "Two relaxed n = 1 stars (N = 1000 each, M = R = 1) collide head on at a closing speed of 4 "
      "(about 5 times their central sound speed), with Monaghan's artificial viscosity (thesis "
      "eq. 30-31, alpha = 1, beta = 2) and without it. §4.1.2: pressure alone rarely stops "
      "particles of colliding bodies from streaming through each other. Measured up to t = 1.25 "
      "(the centres meet at 0.5): the fraction of particles whose nearest neighbour belongs to the "
      "other body, at its largest over the run (sampled every 0.125).";
  const RelaxedStar& star = context.relaxed_star({1.0, 1000, {}});
  auto collide = [&](bool viscosity) {
    Particles a = star.particles, b = star.particles;
    for (std::size_t i = 0; i < a.size(); ++i) {
      a.position[i].x() -= 1.0;
      a.velocity[i] = Vec3(2, 0, 0);
      b.position[i].x() += 1.0;
      b.velocity[i] = Vec3(-2, 0, 0);
      b.body[i] = 1;
    }
    a.append(b);
    PhysicsConfig physics = run_physics(star.physics, context.fault());
    physics.hydro.viscosity_enabled = viscosity;
    Simulation sim(physics, std::move(a), {});
    sim.initialise(true);
    double deepest = 0;  // the largest overlap while the stars pass through each other
    advance(sim, 1.25, 0.125, [&](const Simulation& s) {
      deepest = std::max(deepest, cross_body_fraction(s.gas()));
      return true;
    });
    return deepest;
  };
  const Stopwatch clock;
  const double with = collide(true);
  const double without = collide(false);
  c.checks.push_back(make_check(
      {.name = "interpenetration",
       .metric = "cross-body nearest-neighbour fraction without viscosity / with it",
       .value = without / std::max(with, 1e-3),
       .comparison = report::Comparison::at_least,
       .tolerance = 2,
       .reason = "without viscosity the bodies' particles must mix measurably more (twice as many "
                 "cross-body neighbours) for the failure to be detected",
       .verdict =
           fmt::format("Without viscosity {:.1f} % of the particles have a nearest neighbour from "
                       "the other star, with it {:.1f} %: pressure alone lets them interpenetrate.",
                       100 * without, 100 * with),
       .seconds = clock.seconds(),
       .noise = 0.3}));
  c.charts = {{"Interpenetration of colliding stars", "artificial viscosity (1 on, 0 off)",
               "cross-body nearest-neighbour fraction", false, false,
               {points("largest over the run", {1, 0}, {with, without})},
               "The fraction of particles whose nearest neighbour is from the other body: it "
               "rises when viscosity is off."}};
  return c;
}

report::Case failure_poly6_pressure(Context& context) {
  report::Case c;
  c.name = "failure_poly6_pressure";
  c.description =
      "The n = 1 star (N = 1000) relaxed with poly6's gradient for the pressure force instead of "
      "spiky's (thesis §3.5.2): poly6's gradient vanishes as r -> 0, so close particles stop "
      "repelling and clump in pairs. Measured by the distribution of the nearest-neighbour "
      "distance over the local spacing (m/rho)^(1/3): the fraction below 0.5.";
  const Stopwatch clock;
  const RelaxedStar& spiky = context.relaxed_star({1.0, 1000, {}});
  const RelaxedStar& poly6 =
      context.relaxed_star({1.0, 1000, {kernels::KernelName::poly6, kernels::KernelName::poly6}});
  auto ratios = [&](const RelaxedStar& star) {
    Simulation sim(star.physics, star.particles, {});
    sim.initialise(true);
    return nearest_neighbour_ratios(sim.gas());
  };
  const std::vector<double> r_spiky = ratios(spiky), r_poly6 = ratios(poly6);
  const double paired_spiky = fraction_below(r_spiky, 0.5), paired_poly6 = fraction_below(r_poly6, 0.5);
  c.checks.push_back(make_check(
      {.name = "pairing",
       .metric = "fraction of particles with nearest neighbour < 0.5 spacing, poly6 pressure "
                 "gradient",
       .value = paired_poly6,
       .comparison = report::Comparison::at_least,
       .tolerance = std::max(0.05, 5 * paired_spiky),
       .reason =
           "pairing shows as a separate population near 0: at least 5 % of the particles, and five "
           "times the spiky star's fraction",
       .verdict =
           fmt::format("With poly6's gradient {:.1f} % of the particles sit closer than half a "
                       "spacing to a neighbour, against {:.1f} % with spiky's: they pair.",
                       100 * paired_poly6, 100 * paired_spiky),
       .seconds = clock.seconds(),
       .noise = 0.3}));
  const Histogram hs = histogram(r_spiky, 0, 1.6, 32), hp = histogram(r_poly6, 0, 1.6, 32);
  c.charts = {{"Nearest-neighbour distances", "nearest-neighbour distance / (m/rho)^(1/3)",
               "fraction of particles", false, false,
               {line("spiky gradient (thesis)", hs.centre, hs.fraction),
                line("poly6 gradient", hp.centre, hp.fraction)},
               "Spiky keeps neighbours near one spacing apart; with poly6's gradient a second "
               "population of pairs appears near zero (thesis §3.5.2)."}};
  return c;
}

report::Case failure_global_smoothing(Context& context) {
  report::Case c;
  c.name = "failure_global_smoothing";
  c.description =
      "The relaxed n = 1.5 star (N = 1000; rho_c = 6 rho_mean) with one global smoothing length "
      "for every particle (the mean of the adaptive ones) against eq. (49)'s adaptive h: the "
      "neighbour-count histogram (thesis Figures 12 and 13). Measured: the relative standard "
      "deviation of the neighbour count.";
  const Stopwatch clock;
  const RelaxedStar& star = context.relaxed_star({1.5, 1000, {}});
  Simulation adaptive(star.physics, star.particles, {});
  adaptive.initialise(true);
  const std::vector<double> counts_adaptive = neighbour_counts(adaptive.gas());
  const double mean_h = std::accumulate(adaptive.gas().smoothing_length.begin(),
                                        adaptive.gas().smoothing_length.end(), 0.0) /
                        static_cast<double>(adaptive.gas().size());
  PhysicsConfig global = star.physics;
  global.hydro.smoothing.h_min = global.hydro.smoothing.h_max = mean_h;
  Particles fixed = star.particles;
  std::fill(fixed.smoothing_length.begin(), fixed.smoothing_length.end(), mean_h);
  Simulation one_h(global, std::move(fixed), {});
  one_h.initialise(true);
  const std::vector<double> counts_global = neighbour_counts(one_h.gas());
  const Spread a = spread(counts_adaptive), g = spread(counts_global);
  const double width_a = a.deviation / a.mean, width_g = g.deviation / g.mean;
  c.checks.push_back(make_check(
      {.name = "histogram_width",
       .metric = "relative width of the neighbour-count histogram, global h / adaptive",
       .value = width_g / width_a,
       .comparison = report::Comparison::at_least,
       .tolerance = 3,
       .reason =
           "adaptive h holds the count near 57 to within discreteness (~10 %); a global h follows "
           "the density contrast of the star, so the width must be several times larger",
       .verdict = fmt::format(
           "Neighbour counts: adaptive {:.0f} +- {:.0f}, global h {:.0f} +- {:.0f}: one "
           "h undersmooths the envelope and oversmooths the core.",
           a.mean, a.deviation, g.mean, g.deviation),
       .seconds = clock.seconds(),
       .noise = 0.3}));
  const Histogram ha = histogram(counts_adaptive, 0, 300, 60),
                  hg = histogram(counts_global, 0, 300, 60);
  c.charts = {{"Neighbour counts: adaptive against global h", "neighbours within h",
               "fraction of particles", false, false,
               {line("adaptive h (eq. 49)", ha.centre, ha.fraction),
                line("one global h", hg.centre, hg.fraction)},
               "Adaptive h keeps every particle near the target of 57 (thesis Figure 13); one "
               "global h gives the dense core hundreds and the envelope a handful (Figure 12)."}};
  return c;
}

report::Case failure_barnes_hut_momentum(Context& context) {
  report::Case c;
  c.name = "failure_barnes_hut_momentum";
  c.description =
      "The thesis's Figure 39 experiment (also `sphlab bench momentum`): a cold uniform "
      "cloud of 1000 particles at rest collapses under its own gravity for 200 equal steps over "
      "half a free-fall time; the total momentum per unit mass |P|/M after each step, with "
      "direct summation, Barnes-Hut (theta 0.5) and the fmm cell-cell method. Barnes-Hut's "
      "particle-cell forces are not pairwise, so P drifts; the others keep it at round-off.";
  const Particles cloud = ic::uniform_ball(1000, 1);
  const double t_ff = analytic::free_fall_time(3.0 / (4.0 * pi), 1.0);
  const std::vector<std::pair<std::string, gravity::Method>> methods{
      {"direct", gravity::DirectSettings{}},
      {"barnes-hut", gravity::BarnesHutSettings{0.5, false}},
      {"fmm", gravity::FmmSettings{}}};
  report::Chart chart{"Momentum of a collapsing cloud (thesis Figure 39)", "step", "|P| / M",
                      false, true, {},
                      "Barnes-Hut's momentum wanders off zero; direct summation and fmm stay at "
                      "round-off."};
  std::vector<double> final_drift;
  const Stopwatch clock;
  for (const auto& [name, method] : methods) {
    PhysicsConfig physics;
    physics.hydro.enabled = false;
    physics.gravity.G = context.fault() == Fault::strong_gravity ? 1.2 : 1.0;
    physics.gravity.softening = 0.05;
    physics.gravity.method = method;
    physics.timestep.fixed_dt = 0.5 * t_ff / 200;
    Simulation sim(physics, cloud, {});
    sim.initialise();
    std::vector<double> steps, drift;
    Observer sampler;
    sampler.on_step = [&](Simulation& s, const StepRecord& step) {
      steps.push_back(static_cast<double>(step.step));
      drift.push_back(std::max(s.diagnostics().momentum.norm(), 1e-20));
      return step.step < 200 ? Verdict::go_on : Verdict::stop;
    };
    drive(sim, {.landing = Schedule::Landing::none}, validation_limits(), sampler);
    final_drift.push_back(drift.back());
    chart.series.push_back(line(name, steps, drift));
  }
  const double pairwise = std::max(final_drift[0], final_drift[2]);
  c.checks.push_back(make_check(
      {.name = "barnes_hut_drift",
       .metric = "|P|/M after 200 steps, Barnes-Hut over the larger of direct and fmm",
       .value = final_drift[1] / pairwise,
       .comparison = report::Comparison::at_least,
       .tolerance = 1e3,
       .reason =
           "round-off leaves ~1e-16 per step for the pairwise methods; Barnes-Hut's force error of "
           "~1e-3 does not cancel between particles, so its drift must exceed theirs by orders of "
           "magnitude",
       .verdict =
           fmt::format("|P|/M after 200 steps: Barnes-Hut {:.2e}, direct {:.2e}, fmm {:.2e}.",
                       final_drift[1], final_drift[0], final_drift[2]),
       .seconds = clock.seconds(),
       .noise = 1.0}));
  c.checks.push_back(make_check(
      {.name = "fmm_round_off",
       .metric = "|P|/M after 200 steps with fmm",
       .value = final_drift[2],
       .comparison = report::Comparison::at_most,
       .tolerance = 1e-12,
       .reason =
           "Dehnen's cell-cell interactions act equally and oppositely on both cells: round-off "
           "only, ~1e-16 per step and particle",
       .noise = 1.0}));
  c.charts = {chart};
  return c;
}

}  // namespace sphlab::validation
