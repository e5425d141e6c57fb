// Pressureless collapse: a cold uniform sphere follows the homologous free-fall solution and
// reaches the centre at t_ff.
#include <fmt/format.h>

#include <cmath>

#include "common/constants.hpp"
#include "sim/analytic/collapse.hpp"
#include "validate/cases/cases.hpp"
#include "validate/cases/checks.hpp"
#include "validate/cases/conservation.hpp"
#include "validate/cases/measures.hpp"
#include "validate/cases/stars.hpp"

namespace sphlab::validation {

namespace {

using constants::pi;
const double mean_density = 3.0 / (4.0 * pi);

// Fits are made while the radius is above this fraction of its start: below it the softening
// length is no longer small against the radius and discreteness grows.
constexpr double fit_floor = 0.3;

double analytic_fraction(double tau) {
  return analytic::collapse_radius_fraction(std::min(std::max(tau, 0.0), 1.0));
}

// The collapse time t_c that fits R(t)/R(0) = f(t / t_c) best (least squares over the samples
// above fit_floor), by golden-section search over [0.7, 1.3] t_ff.
double fitted_collapse_time(const std::vector<double>& t, const std::vector<double>& r) {
  auto misfit = [&](double t_c) {
    double sum = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (r[k] >= fit_floor) sum += std::pow(r[k] - analytic_fraction(t[k] / t_c), 2);
    return sum;
  };
  const double golden = 0.5 * (std::sqrt(5.0) - 1);
  double a = 0.7, b = 1.3;
  for (int it = 0; it < 80; ++it) {
    const double x1 = b - golden * (b - a), x2 = a + golden * (b - a);
    (misfit(x1) < misfit(x2) ? b : a) = misfit(x1) < misfit(x2) ? x2 : x1;
  }
  return 0.5 * (a + b);
}

}  // namespace

ColdCollapseSettings cold_collapse_settings(Tier tier) {
  ColdCollapseSettings s;
  s.particles = tier == Tier::quick ? 1000 : 4000;
  return s;
}

PhysicsConfig cold_collapse_physics(const ColdCollapseSettings& settings) {
  PhysicsConfig physics;
  physics.hydro.enabled = false;
  physics.gravity.G = unit_G;
  physics.gravity.method = gravity::DirectSettings{};
  physics.gravity.softening = settings.softening;
  physics.timestep.courant = settings.courant;
  return physics;
}

ColdCollapseResult cold_collapse(Context& context, const ColdCollapseSettings& settings,
                                 const PhysicsConfig* physics_override, bool record) {
  const Stopwatch clock;
  PhysicsConfig physics = physics_override ? *physics_override : cold_collapse_physics(settings);
  if (!physics_override && context.fault() == Fault::strong_gravity)
    physics.gravity.G = 1.2 * unit_G;
  physics = run_physics(physics, context.fault());

  Simulation sim(physics, uniform_sphere(settings.particles), {});
  sim.initialise();
  const double t_ff = analytic::free_fall_time(mean_density, unit_G);
  ColdCollapseResult out;
  double r10 = 0, r50 = 0, r90 = 0;
  const DriveOutcome result = advance(sim, 0.95 * t_ff, 0.01 * t_ff, [&](const Simulation& s) {
    const double a = lagrangian_radius(s.gas(), 0.1), b = lagrangian_radius(s.gas(), 0.5),
                 c = lagrangian_radius(s.gas(), 0.9);
    if (out.t.empty()) r10 = a, r50 = b, r90 = c;
    out.t.push_back(s.time() / t_ff);
    out.r10.push_back(a / r10);
    out.r50.push_back(b / r50);
    out.r90.push_back(c / r90);
    return c / r90 >= fit_floor;  // nothing is measured below the fit floor
  });
  out.collapse_time = fitted_collapse_time(out.t, out.r90);
  double sum2 = 0;
  int count = 0;
  for (std::size_t k = 0; k < out.t.size(); ++k)
    if (out.t[k] <= 0.9) {
      sum2 += std::pow(out.r90[k] - analytic_fraction(out.t[k]), 2);
      ++count;
    }
  out.curve_error = std::sqrt(sum2 / std::max(count, 1));
  out.seconds = clock.seconds();
  if (record)
    context.record(conservation_record(
        "jeans_cold_collapse", fmt::format("N{}", settings.particles),
        fmt::format("cold collapse, N = {}, to {:.2f} t_ff", settings.particles,
                    sim.time() / t_ff),
        physics, result));
  return out;
}

report::Case cold_collapse_case(Context& context, const ColdCollapseSettings& settings) {
  report::Case c;
  c.name = "jeans_cold_collapse";
  c.description = fmt::format(
      "A cold (pressureless: hydro off) uniform sphere, M = R = G = 1, N = {} on a lattice, "
      "released from rest, against the homologous free-fall solution R/R0 = cos^2 beta, t/t_ff "
      "= (2/pi)(beta + sin beta cos beta) with t_ff = (3 pi / (32 G rho))^(1/2) (Carroll & "
      "Ostlie §12.2): every shell arrives at the centre together. Direct-summation gravity with "
      "Plummer softening {:g} R: small against the radius until R/R0 = {:g}, below which the "
      "fit stops (at 0.3 R0 it weakens the pull by (1 + (eps/R)^2)^(-3/2), 0.2 %), and large "
      "enough that no pair of the lattice's particles, 0.16 R apart at N = 1000, scatters. The "
      "collapse time is fitted to the 90 %-mass radius (least squares on R/R0 >= {:g}).",
      settings.particles, settings.softening, fit_floor, fit_floor);
  const ColdCollapseResult run = cold_collapse(context, settings);
  c.checks.push_back(make_check(
      {.name = "collapse_time",
       .metric = "fitted collapse time of the 90 %-mass radius, t_c / t_ff",
       .value = run.collapse_time,
       .comparison = report::Comparison::within,
       .tolerance = 0.05,
       .expected = 1,
       .reason = "5 % of t_ff; softening and discreteness shift it far less (softening 0.2 % of "
                 "the pull at the fit's end, the lattice's edge shell a fraction of a spacing)",
       .seconds = run.seconds,
       .noise = 0.2}));
  c.checks.push_back(make_check(
      {.name = "radius_curve",
       .metric = "rms |R_90/R_90(0) - analytic| for t <= 0.9 t_ff",
       .value = run.curve_error,
       .comparison = report::Comparison::at_most,
       .tolerance = 0.02,
       .reason =
           "a 5 % error in the collapse time shifts the curve by up to 0.05 (dR/d tau ~ 1 near "
           "0.9 t_ff); a homologous collapse at the right rate stays within 0.02",
       .noise = 0.2}));
  std::vector<double> tau, exact;
  for (int k = 0; k <= 100; ++k) {
    tau.push_back(0.0095 * k);
    exact.push_back(analytic_fraction(0.0095 * k));
  }
  c.charts = {{"Cold collapse: Lagrangian radii against free fall", "t / t_ff", "R / R(0)", false,
               false,
               {line("homologous free fall", tau, exact), points("10 % of the mass", run.t, run.r10),
                points("50 %", run.t, run.r50), points("90 %", run.t, run.r90)},
               fmt::format("All shells fall together, as the homologous solution has it; the "
                           "fitted collapse time is {:.4f} t_ff.",
                           run.collapse_time)}};
  return c;
}

}  // namespace sphlab::validation
