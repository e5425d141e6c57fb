// Jeans collapse: uniform isothermal spheres collapse when their mass exceeds the Jeans mass and
// do not below it; the threshold the code shows, against the thesis's eq. (63) and the virial
// form.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "validate/analytic/collapse.hpp"
#include "validate/analytic/jeans.hpp"
#include "validate/cases/cases.hpp"
#include "validate/cases/checks.hpp"
#include "validate/cases/conservation.hpp"
#include "validate/cases/measures.hpp"
#include "validate/cases/stars.hpp"

namespace sphlab::validation {

namespace {

constexpr double pi = 3.14159265358979323846;
const double mean_density = 3.0 / (4.0 * pi);  // M = R = 1

// The sound speed that puts a uniform sphere of M = R = 1 at `mass_ratio` = M / M_J: with the
// virial Jeans mass (analytic::jeans_mass_virial), M / M_J = (G M / (5 c_s^2 R))^(3/2).
double sound_speed_for(double mass_ratio) {
  return std::sqrt(unit_G / 5.0 * std::pow(mass_ratio, -2.0 / 3.0));
}

struct JeansRun {
  double mass_ratio = 0;
  double peak_growth = 0;  // max rho_c(t) / rho_c(0) within the run
  bool collapsed = false;
  double collapse_time = report::not_a_number;  // t / t_ff at 10x, if it got there
  double seconds = 0;
  std::vector<double> t, growth;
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
  const double start = central_density(sim.gas());
  const RunResult result = advance(
      sim, settings.end_free_fall_times * t_ff, 0.02 * t_ff, [&](const Simulation& s) {
        const double growth = central_density(s.gas()) / start;
        run.t.push_back(s.time() / t_ff);
        run.growth.push_back(growth);
        run.peak_growth = std::max(run.peak_growth, growth);
        if (growth >= settings.collapse_growth && !run.collapsed) {
          run.collapsed = true;
          run.collapse_time = s.time() / t_ff;
        }
        return !run.collapsed;  // collapsed: the criterion is met, stop before the singularity
      });
  run.seconds = clock.seconds();
  if (record)
    context.record(conservation_record(
        "jeans_collapse", fmt::format("M{:g}MJ", mass_ratio),
        fmt::format("isothermal sphere M = {:g} M_J, N = {}, to {:.2f} t_ff", mass_ratio,
                    settings.particles, sim.time() / t_ff),
        physics, result, {1, 1, 1}));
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
    s.scan = {0.75, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0};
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
      "M_J(virial) on. Collapse: the central density (the innermost 2 % of the mass) grows "
      "tenfold within {:g} free-fall times t_ff = (3 pi / (32 G rho))^(1/2). A scan of M / M_J "
      "brackets the threshold the code shows, refined by bisection in log M. Isothermal EOS "
      "(thesis eq. 36), fmm gravity, poly6/spiky, artificial viscosity alpha = 1, beta = 2.",
      settings.particles, thesis_ratio, thesis_ratio, settings.end_free_fall_times);

  report::Chart growth_chart{"Central density of isothermal spheres", "t / t_ff",
                             "rho_c / rho_c(0)", false, true, {},
                             "Spheres above the Jeans mass collapse (central density up tenfold, "
                             "where the run stops); below it pressure wins and the centre "
                             "barely compresses before the sphere re-expands."};
  std::vector<JeansRun> scanned;
  for (const double ratio : settings.mass_ratios) {
    JeansRun run = run_sphere(context, settings, ratio, true);
    const bool above = ratio > 1;
    growth_chart.series.push_back(line(fmt::format("M = {:g} M_J", ratio), run.t, run.growth));
    report::Check check = make_check(
        {fmt::format("M{:g}MJ_{}", ratio, above ? "collapses" : "does_not_collapse"),
         fmt::format("peak central-density growth within {:g} t_ff, M = {:g} M_J(virial)",
                     settings.end_free_fall_times, ratio),
         "", run.peak_growth, above ? report::Comparison::at_least : report::Comparison::at_most,
         settings.collapse_growth, 0,
         above ? "collapse by the case's criterion: a tenfold rise of the central density (the "
                 "core radius halved) within the time"
               : "no collapse: the centre must not rise tenfold (a bounce compresses it by a "
                 "factor of a few at most)",
         fmt::format("{} (peak {:.3g}x{}).", run.collapsed ? "collapsed" : "did not collapse",
                     run.peak_growth,
                     run.collapsed ? fmt::format(", tenfold at {:.2f} t_ff", run.collapse_time)
                                   : ""),
         run.seconds, 0.2});
    check.plot_data = {line("growth", run.t, run.growth)};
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
  std::vector<double> ratios, peaks;
  for (const JeansRun& run : scanned) {
    ratios.push_back(run.mass_ratio);
    peaks.push_back(run.peak_growth);
  }
  const double geometric_middle = std::sqrt(thesis_ratio);  // halfway in log between the forms
  report::Check threshold_check = make_check(
      {"threshold",
       "M / M_J(virial) at which the spheres start to collapse (geometric middle of the final "
       "bracket)",
       "", threshold, report::Comparison::at_least, geometric_middle, 0,
       fmt::format("the geometric middle between eq. (63)'s threshold ({:.3f} M_J(virial)) and "
                   "the virial one (1): above it the simulations are nearer the virial form",
                   thesis_ratio),
       fmt::format("The code's threshold lies between {:.3g} and {:.3g} M_J(virial) = {:.3g} "
                   "and {:.3g} M_J(eq. 63): a factor {:.2f} from the virial one and {:.2f} from "
                   "eq. (63)'s, so nearer {} in log M, for this measure (tenfold central "
                   "density within the run).",
                   below, above, below / thesis_ratio, above / thesis_ratio,
                   std::max(threshold, 1 / threshold),
                   std::max(threshold / thesis_ratio, thesis_ratio / threshold),
                   threshold >= geometric_middle ? "the virial form (5, not 5/2)"
                                                 : "eq. (63)'s form (5/2, not 5)"),
       clock.seconds(), 0.2});
  threshold_check.plot_data = {points("peak growth", ratios, peaks)};
  c.checks.push_back(std::move(threshold_check));

  const double top = *std::max_element(peaks.begin(), peaks.end()) * 1.5;
  report::Chart threshold_chart{
      "Collapse against mass", "M / M_J(virial)", "peak rho_c / rho_c(0) within the run",
      true, true,
      {points("simulations", ratios, peaks),
       line("collapse criterion (10x)", {ratios.front() * 0.8, ratios.back() * 1.2},
            {settings.collapse_growth, settings.collapse_growth}),
       line("M_J eq. (63)", {thesis_ratio, thesis_ratio}, {0.5, top}),
       line("M_J virial", {1, 1}, {0.5, top}),
       line("threshold measured", {threshold, threshold}, {0.5, top})},
      fmt::format("Each point a sphere (the scan and the bisection); the collapsing ones stop at "
                  "tenfold. The measured threshold, {:.3g} M_J(virial), is nearer {} in log M.",
                  threshold, threshold >= geometric_middle ? "the virial Jeans mass"
                                                           : "eq. (63)'s Jeans mass")};
  c.charts = {growth_chart, threshold_chart};
  return c;
}

}  // namespace sphlab::validation
