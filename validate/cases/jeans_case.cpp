// Jeans collapse: uniform isothermal spheres collapse when their mass exceeds the Jeans mass and
// do not below it; the threshold the code shows, against the thesis's eq. (63) and the virial
// form.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "common/constants.hpp"
#include "sim/analytic/collapse.hpp"
#include "sim/analytic/jeans.hpp"
#include "validate/cases/cases.hpp"
#include "validate/cases/checks.hpp"
#include "validate/cases/conservation.hpp"
#include "validate/cases/measures.hpp"
#include "validate/cases/stars.hpp"

namespace sphlab::validation {

namespace {

using constants::pi;
const double mean_density = 3.0 / (4.0 * pi);  // M = R = 1

// The sound speed that puts a uniform sphere of M = R = 1 at `mass_ratio` = M / M_J: with the
// virial Jeans mass (analytic::jeans_mass_virial), M / M_J = (G M / (5 c_s^2 R))^(3/2).
double sound_speed_for(double mass_ratio) {
  return std::sqrt(unit_G / 5.0 * std::pow(mass_ratio, -2.0 / 3.0));
}

struct JeansRun {
  double mass_ratio = 0;
  double smallest_radius = 1;  // min r_50(t) / r_50(0) within the run
  bool collapsed = false;
  double collapse_time = report::not_a_number;  // t / t_ff when r_50 reached the criterion
  double seconds = 0;
  std::vector<double> t, radius;  // r_50(t) / r_50(0)
};

JeansRun run_sphere(Context& context, const JeansSettings& settings, double mass_ratio,
                    bool record) {
  const Stopwatch clock;
  PhysicsConfig physics;
  const double slow = context.fault() == Fault::slow_sound ? 0.5 : 1.0;
  physics.eos = eos::Isothermal{slow * sound_speed_for(mass_ratio)};
  physics.gravity.G = unit_G;
  physics.gravity.method = gravity::FmmSettings{};
  physics.gravity.softening = case_softening(settings.particles);
  physics = run_physics(physics, context.fault());

  Simulation sim(physics, uniform_sphere(settings.particles), {});
  sim.initialise(true);
  const double t_ff = analytic::free_fall_time(mean_density, unit_G);
  JeansRun run;
  run.mass_ratio = mass_ratio;
  const double start = lagrangian_radius(sim.gas(), 0.5);
  const DriveOutcome result =
      advance(sim, settings.end_free_fall_times * t_ff, 0.02 * t_ff, [&](const Simulation& s) {
        const double radius = lagrangian_radius(s.gas(), 0.5) / start;
        run.t.push_back(s.time() / t_ff);
        run.radius.push_back(radius);
        run.smallest_radius = std::min(run.smallest_radius, radius);
        if (radius <= settings.collapse_radius && !run.collapsed) {
          run.collapsed = true;
          run.collapse_time = s.time() / t_ff;
        }
        return !run.collapsed;  // collapsed: the criterion is met, stop before the singularity
      });
  run.seconds = clock.seconds();
  if (record)
    context.record(
        conservation_record("jeans_collapse", fmt::format("M{:g}MJ", mass_ratio),
                            fmt::format("isothermal sphere M = {:g} M_J, N = {}, to {:.2f} t_ff",
                                        mass_ratio, settings.particles, sim.time() / t_ff),
                            physics, result));
  return run;
}

}  // namespace

JeansSettings jeans_settings(Tier tier) {
  JeansSettings s;
  if (tier == Tier::quick) {
    s.particles = 1000;
    s.scan = {0.75, 1.0, 1.5};
    s.bisection_steps = 2;
  } else {
    s.particles = 4000;
    s.scan = {0.35, 0.75, 1.0, 1.5, 3.0};
    s.bisection_steps = 3;
  }
  return s;
}

report::Case jeans_case(Context& context, const JeansSettings& settings) {
  report::Case c;
  c.name = "jeans_collapse";
  const double thesis_ratio = 1.0 / std::pow(2.0, 1.5);  // M_J(eq. 63) / M_J(virial)
  c.description = fmt::format(
      "Uniform isothermal spheres (M = R = G = 1, N = {}, lattice, at rest) with the sound speed "
      "that sets M / M_J, M_J the virial Jeans mass (5 c_s^2 / G)^(3/2) (3 / (4 pi rho))^(1/2) "
      "(Carroll & Ostlie §12.2). The thesis's eq. (63) has 5/2 where the virial derivation has 5: "
      "its M_J is 2^(-3/2) = {:.3f} times the virial one, so it predicts collapse from M = {:.3f} "
      "M_J(virial) on. Collapse: the half-mass radius r_50 falls to {:g} of its start (the mean "
      "density inside it up {:.1f}x) within {:g} free-fall times t_ff = (3 pi / (32 G rho))^(1/2); "
      "a pressureless sphere gets there at {:.3f} t_ff. Not the central density: a free "
      "uniform sphere has no pressure gradient inside until the rarefaction from its edge, "
      "moving in at c_s, arrives, so its centre falls freely until then and rises 40x even at "
      "0.25 M_J (in the continuum: the wave covers 2 c_s t_ff of Lagrangian radius by t_ff); an "
      "SPH run resolves that spike the better the more particles it has, so a central-density "
      "criterion does not converge with N (at 0.5 M_J it gave 4.7x, 7.2x, 11x, 17x at N = 1000 "
      "... 8000), while r_50 does. A scan of M / M_J brackets the threshold the code shows, "
      "refined by bisection in log M. Isothermal EOS (thesis eq. 36), fmm gravity, poly6/spiky, "
      "artificial viscosity alpha = 1, beta = 2.",
      settings.particles, thesis_ratio, thesis_ratio, settings.collapse_radius,
      std::pow(settings.collapse_radius, -3), settings.end_free_fall_times,
      analytic::collapse_time_fraction(settings.collapse_radius));

  report::Chart radius_chart{"Half-mass radius of isothermal spheres", "t / t_ff",
                             "r_50 / r_50(0)", false, true, {},
                             "Spheres above the Jeans mass collapse (the run stops when the "
                             "half-mass radius meets the criterion); below it pressure wins and "
                             "the sphere expands."};
  std::vector<JeansRun> scanned;
  for (const double ratio : settings.mass_ratios) {
    JeansRun run = run_sphere(context, settings, ratio, true);
    const bool above = ratio > 1;
    radius_chart.series.push_back(line(fmt::format("M = {:g} M_J", ratio), run.t, run.radius));
    report::Check check = make_check(
        {.name = fmt::format("M{:g}MJ_{}", ratio, above ? "collapses" : "does_not_collapse"),
         .metric = fmt::format("smallest r_50 / r_50(0) within {:g} t_ff, M = {:g} M_J(virial)",
                               settings.end_free_fall_times, ratio),
         .value = run.smallest_radius,
         .comparison = above ? report::Comparison::at_most : report::Comparison::at_least,
         .tolerance = settings.collapse_radius,
         .reason =
             above ? fmt::format("collapse by the case's criterion: the half-mass radius down to "
                                 "{:g} of its start (the mean density inside it up {:.1f}x) within "
                                 "the time",
                                 settings.collapse_radius, std::pow(settings.collapse_radius, -3))
                   : fmt::format("no collapse: the half-mass radius must stay above {:g} of its "
                                 "start (below the Jeans mass it shrinks by ten per cent at most "
                                 "before the sphere expands; above, once it passes 0.9 it goes on "
                                 "to collapse)",
                                 settings.collapse_radius),
         .verdict = fmt::format(
             "{} (smallest r_50 {:.3g} of the start{}).",
             run.collapsed ? "collapsed" : "did not collapse", run.smallest_radius,
             run.collapsed ? fmt::format(", {:g} of it at {:.2f} t_ff; without "
                                         "pressure {:.3f} t_ff",
                                         settings.collapse_radius, run.collapse_time,
                                         analytic::collapse_time_fraction(settings.collapse_radius))
                           : ""),
         .seconds = run.seconds,
         .noise = 0.2});
    check.plot_data = {line("r_50", run.t, run.radius)};
    c.checks.push_back(std::move(check));
    scanned.push_back(std::move(run));
  }

  // The threshold: bracket from the runs so far and the scan, then bisect in log M.
  const Stopwatch clock;
  for (const double ratio : settings.scan)
    scanned.push_back(run_sphere(context, settings, ratio, false));
  double below = 0, above = 1e30;
  for (const JeansRun& run : scanned) {
    if (!run.collapsed) below = std::max(below, run.mass_ratio);
  }
  for (const JeansRun& run : scanned)
    if (run.collapsed && run.mass_ratio > below) above = std::min(above, run.mass_ratio);
  for (int step = 0; step < settings.bisection_steps && above < 1e30 && below > 0; ++step) {
    const double mid = std::sqrt(below * above);
    JeansRun run = run_sphere(context, settings, mid, false);
    (run.collapsed ? above : below) = mid;
    scanned.push_back(std::move(run));
  }
  const double threshold = std::sqrt(below * above);
  std::sort(scanned.begin(), scanned.end(),
            [](const JeansRun& a, const JeansRun& b) { return a.mass_ratio < b.mass_ratio; });
  std::vector<double> ratios, smallest;
  for (const JeansRun& run : scanned) {
    ratios.push_back(run.mass_ratio);
    smallest.push_back(run.smallest_radius);
  }
  const double geometric_middle = std::sqrt(thesis_ratio);  // halfway in log between the forms
  report::Check threshold_check = make_check(
      {.name = "threshold",
       .metric =
           "M / M_J(virial) at which the spheres start to collapse (geometric middle of the final "
           "bracket)",
       .value = threshold,
       .comparison = report::Comparison::within,
       .tolerance = 0.5 * (1 + thesis_ratio),
       .expected = 0.5 * (1 - thesis_ratio),
       .reason =
           fmt::format("between the two estimates, eq. (63)'s ({:.3f} M_J(virial)) and the virial "
                       "one (1), which differ only in weighing the thermal energy K or 2K against "
                       "|W| and both assume the sphere stays uniform; the threshold scales as "
                       "(c_s^2 / G)^(3/2), so a pressure or gravity wrong by a factor moves it out "
                       "(sound speed halved: 8x)",
                       thesis_ratio),
       .verdict = fmt::format(
           "The code's threshold lies between {:.3g} and {:.3g} M_J(virial) = {:.3g} "
           "and {:.3g} M_J(eq. 63): a factor {:.2f} from the virial one and {:.2f} from "
           "eq. (63)'s, so nearer {} in log M, for this measure (r_50 down to "
           "the criterion within the run).",
           below, above, below / thesis_ratio, above / thesis_ratio,
           std::max(threshold, 1 / threshold),
           std::max(threshold / thesis_ratio, thesis_ratio / threshold),
           threshold >= geometric_middle ? "the virial form (5, not 5/2)"
                                         : "eq. (63)'s form (5/2, not 5)"),
       .seconds = clock.seconds(),
       .noise = 0.2});
  threshold_check.plot_data = {points("smallest r_50", ratios, smallest)};
  c.checks.push_back(std::move(threshold_check));

  const double bottom = *std::min_element(smallest.begin(), smallest.end()) * 0.7, top = 1.5;
  report::Chart threshold_chart{
      "Collapse against mass",
      "M / M_J(virial)",
      "smallest r_50 / r_50(0) within the run",
      true,
      true,
      {points("simulations", ratios, smallest),
       line("collapse criterion", {ratios.front() * 0.8, ratios.back() * 1.2},
            {settings.collapse_radius, settings.collapse_radius}),
       line("M_J eq. (63)", {thesis_ratio, thesis_ratio}, {bottom, top}),
       line("M_J virial", {1, 1}, {bottom, top}),
       line("threshold measured", {threshold, threshold}, {bottom, top})},
      fmt::format(
          "Each point a sphere (the scan and the bisection); the collapsing ones stop "
          "at the criterion. The measured threshold, {:.3g} M_J(virial), is nearer {} in "
          "log M.",
          threshold,
          threshold >= geometric_middle ? "the virial Jeans mass" : "eq. (63)'s Jeans mass")};
  c.charts = {radius_chart, threshold_chart};
  return c;
}

}  // namespace sphlab::validation
