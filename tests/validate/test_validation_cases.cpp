// The validation cases at test sizes: each passes with the physics as built, and fails when the
// physics routine it checks is deliberately broken (validate/cases/options.hpp's Fault, a
// test-only switch that neither the command line nor any scene can reach).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sim/analytic/roche.hpp"
#include "validate/cases/cases.hpp"
#include "validate/cases/conservation.hpp"
#include "validate/cases/gresho_case.hpp"
#include "validate/cases/kelvin_helmholtz_case.hpp"
#include "validate/cases/radial.hpp"
#include "validate/cases/registry.hpp"
#include "validate/report/write_report.hpp"

#include <omp.h>

namespace sphlab::validation {
namespace {

// As `sphlab validate` does: threads only where the machine's load leaves cores free (these small
// runs lose more to waiting threads on a busy machine than they gain).
Context context_with(Fault fault) {
  omp_set_dynamic(1);
  return Context(Options{Tier::quick, fault});
}

bool all_passed(const report::Case& c) {
  const report::Totals t = report::totals(c);
  return t.checks > 0 && t.failed == 0 && t.not_run == 0;
}

// The names of the checks that failed, for the failure message.
std::string failed_checks(const report::Case& c) {
  std::string names;
  for (const report::Check& check : c.checks)
    if (!check.passed)
      names += check.name + " = " + std::to_string(check.value) + " (tolerance " +
               std::to_string(check.tolerance) + ") ";
  return names;
}

bool check_failed(const report::Case& c, const std::string& name) {
  for (const report::Check& check : c.checks)
    if (check.name == name) return check.run && !check.passed;
  ADD_FAILURE() << "no check " << name << " in " << c.name;
  return false;
}

PolytropeSettings small_polytrope() {
  PolytropeSettings s;
  s.stars = {{1.0, 1000}};  // at N = 500 the held star loses its envelope (known problem)
  return s;
}

JeansSettings small_jeans() {
  JeansSettings s;
  s.particles = 500;
  s.mass_ratios = {0.5, 2};
  s.scan = {};
  s.bisection_steps = 0;
  return s;
}

ColdCollapseSettings small_cold_collapse() {
  ColdCollapseSettings s;
  s.particles = 500;
  return s;
}

RocheSettings small_roche(std::vector<double> distances) {
  RocheSettings s;
  s.particles = 250;
  s.distances = std::move(distances);
  s.orbits = 1;
  s.bisection_steps = 0;
  return s;
}

TEST(Analytic, RocheLobeOfASmallMoonIsEggletonsLimit) {
  // For q -> 0 Eggleton's fit tends to 0.49 q^(1/3) / (1 + ...), i.e. r_L = 0.49 q^(1/3) a to
  // first order; at the Earth-Moon ratio the next terms make 0.1090 (1e-4: four digits).
  EXPECT_NEAR(analytic::roche_lobe_radius(1 / 81.3, 1.0), 0.1090, 1e-4);
  EXPECT_NEAR(analytic::roche_lobe_filling_distance(2.0, 81.3, 1.0),
              2.0 / analytic::roche_lobe_radius(1 / 81.3, 1.0), 1e-12);
}

TEST(KernelCase, PassesAndFailsWithAMisnormalisedKernel) {
  Context good = context_with(Fault::none);
  const report::Case ok = kernel_case(good);
  EXPECT_TRUE(all_passed(ok)) << failed_checks(ok);
  Context broken = context_with(Fault::kernel_normalisation);
  const report::Case bad = kernel_case(broken);
  EXPECT_TRUE(check_failed(bad, "poly6_normalisation"));
}

TEST(PolytropeCase, PassesAndFailsWithWeakPressure) {
  Context good = context_with(Fault::none);
  const report::Case ok = polytrope_case(good, small_polytrope());
  EXPECT_TRUE(all_passed(ok)) << failed_checks(ok);
  EXPECT_TRUE(all_passed(conservation_case(good)));
  Context broken = context_with(Fault::weak_pressure);
  EXPECT_TRUE(check_failed(polytrope_case(broken, small_polytrope()), "n1_density_error"));
}

TEST(ConservationCase, FailsWhenTheRelaxationDragIsLeftOn) {
  // A relaxed star is at rest, so the drag has nothing to take; a collapse loses its energy.
  Context good = context_with(Fault::none);
  cold_collapse_case(good, small_cold_collapse());
  const report::Case ok = conservation_case(good);
  EXPECT_TRUE(all_passed(ok)) << failed_checks(ok);
  Context broken = context_with(Fault::drag_left_on);
  cold_collapse_case(broken, small_cold_collapse());
  EXPECT_TRUE(check_failed(conservation_case(broken), "jeans_cold_collapse.N500.energy"));
}

TEST(JeansCase, PassesAndFailsWithTooSlowASoundSpeed) {
  Context good = context_with(Fault::none);
  const report::Case ok = jeans_case(good, small_jeans());
  EXPECT_TRUE(all_passed(ok)) << failed_checks(ok);
  Context broken = context_with(Fault::slow_sound);
  EXPECT_TRUE(check_failed(jeans_case(broken, small_jeans()), "M0.5MJ_does_not_collapse"));
}

TEST(ColdCollapseCase, PassesAndFailsWithTooStrongGravity) {
  Context good = context_with(Fault::none);
  const report::Case ok = cold_collapse_case(good, small_cold_collapse());
  EXPECT_TRUE(all_passed(ok)) << failed_checks(ok);
  Context broken = context_with(Fault::strong_gravity);
  EXPECT_TRUE(check_failed(cold_collapse_case(broken, small_cold_collapse()), "collapse_time"));
}

TEST(RocheCase, PassesAndFailsWithTooHeavyAPlanet) {
  Context good = context_with(Fault::none);
  const report::Case ok = roche_case(good, small_roche({0.6, 1.6}));
  // Two distances bracket the limit; the bisection is left out at this size.
  EXPECT_FALSE(check_failed(ok, "d0.6_disrupted"));
  EXPECT_FALSE(check_failed(ok, "d1.6_survives"));
  Context broken = context_with(Fault::heavy_planet);
  EXPECT_TRUE(check_failed(roche_case(broken, small_roche({1.6})), "d1.6_survives"));
}

// One method's tube at n = 20: each wave within half the support radius h of its exact
// position at t = 0.2 (SPH cannot place a jump finer than its kernel). In the periodic box with
// global steps mass is exact (nothing is accreted), momentum is conserved to round-off (pair
// forces cancel across the faces through the odd minimum image, sim/core/domain.hpp: ~1e-16 per
// term over ~30 steps), and energy to the leapfrog's second-order truncation (1e-3 leaves room
// for the thread count's different sums while a per cent leak fails).
SodRun expect_waves_in_place_and_box_conserving(const SodMethod& method) {
  Context context = context_with(Fault::none);
  SodSettings settings;
  const SodRun run = sod_tube(context, settings, method, 20, false);
  EXPECT_TRUE(run.reached_end) << method.name;
  EXPECT_NEAR(run.measured.shock, run.exact.shock, 0.5 * run.h_at.shock) << method.name;
  EXPECT_NEAR(run.measured.contact, run.exact.contact, 0.5 * run.h_at.contact) << method.name;
  EXPECT_NEAR(run.measured.fan, run.exact.fan, 0.5 * run.h_at.fan) << method.name;
  EXPECT_EQ(run.mass_change, 0.0) << method.name;
  EXPECT_LE(run.momentum_error, 1e-13) << method.name;
  EXPECT_LE(run.energy_error, 1e-3) << method.name;
  return run;
}

TEST(SodTube, WavesStandWhereTheExactSolutionPutsThemAndTheBoxConserves) {
  // The thesis method (6400 particles, a second): measured 0.03 h, 0.13 h and 0.15 h off,
  // energy 4e-5.
  const SodRun run = expect_waves_in_place_and_box_conserving(sod_thesis_method());
  // The exact positions themselves (Toro's star state for gamma = 5/3, S = 1.8445, u* = 0.8412).
  EXPECT_NEAR(run.exact.shock, 0.5 + 0.2 * 1.8445, 2e-4);
  EXPECT_NEAR(run.exact.contact, 0.5 + 0.2 * 0.8412, 2e-4);
}

TEST(SodTube, WithGradHTheWavesStandAndTheBoxConserves) {
  // Wendland C4 at 200 neighbours with the grad-h formulation (14,400 particles): measured
  // 0.03 h, 0.07 h and 0.09 h off, momentum 2e-16 (its pair terms are antisymmetric as the
  // thesis's are), energy 8e-5.
  expect_waves_in_place_and_box_conserving(sod_grad_h_method());
}

TEST(SodCase, PassesAndFailsWithWeakPressure) {
  // Both methods at n = 20, as --quick runs them. 20 % too little pressure slows every wave by
  // sqrt(0.8) and lowers every plateau's pressure: the L1 guards of v and P see it (the wave
  // positions move by less than their tolerance, half a support radius, at this resolution).
  SodSettings small;
  small.resolutions = {20};
  small.methods = {sod_thesis_method(), sod_wendland_method()};
  Context good = context_with(Fault::none);
  const report::Case ok = sod_case(good, small);
  EXPECT_TRUE(all_passed(ok)) << failed_checks(ok);
  EXPECT_TRUE(all_passed(conservation_case(good)));
  Context broken = context_with(Fault::weak_pressure);
  const report::Case bad = sod_case(broken, small);
  EXPECT_TRUE(check_failed(bad, "thesis_l1_v_n20"));  // measured 0.079 against 0.054
  EXPECT_TRUE(check_failed(bad, "thesis_l1_P_n20"));  // 0.111 against 0.028
}

// Every method's checks of a case, by name.
void expect_checks(const report::Case& c, const std::vector<std::string>& suffixes) {
  for (const HydroMethod& method : compared_hydro_methods())
    for (const std::string& suffix : suffixes) {
      const std::string name = method.name + "_" + suffix;
      const auto found = std::find_if(c.checks.begin(), c.checks.end(),
                                      [&](const report::Check& k) { return k.name == name; });
      ASSERT_NE(found, c.checks.end()) << name;
      EXPECT_TRUE(found->run) << name;
      EXPECT_TRUE(std::isfinite(found->value)) << name;
    }
  EXPECT_FALSE(c.charts.empty());
  for (const report::Chart& chart : c.charts) EXPECT_FALSE(chart.caption.empty()) << chart.title;
}

TEST(SedovCase, EveryMethodGetsItsChecksAndTheBlastConserves) {
  // Three tiny resolutions (n = 5, 6, 7: 500 to 1372 particles, a few seconds for all three
  // methods): the checks are made, every run ends, and energy is conserved to the leapfrog's
  // truncation (measured 8e-4 at n = 10; the ledger's 5e-3 holds at any resolution).
  SedovSettings tiny;
  tiny.resolutions = {5, 6, 7};
  Context context = context_with(Fault::none);
  const report::Case c = sedov_case(context, tiny);
  expect_checks(c, {"shock_radius", "energy", "l1_P_order", "l1_rho_order"});
  const SedovRun run = sedov_blast(context, tiny, thesis_hydro_method(), 6, false);
  EXPECT_TRUE(run.reached_end);
  EXPECT_LE(run.energy_error, 5e-3);
  // The exact radius itself: xi0 = 1.1517 for gamma = 5/3, R = xi0 (E t^2 / rho)^(1/5).
  EXPECT_NEAR(run.exact_radius, 1.1517 * std::pow(0.05 * 0.05, 0.2), 1e-4);
  // SPH places the front no finer than its kernel: within the ambient support radius
  // (0.38 at n = 6 for 57 neighbours).
  EXPECT_NEAR(run.shock_radius, run.exact_radius, 0.38);
}

// A uniform density is its own smoothing with any normalised kernel (to Simpson's error); a
// step's smoothing crosses half way at the step less the curvature's shift, which vanishes as
// h / r; and a profile shifted by d is fitted back to d.
TEST(RadialSmoothing, KeepsAUniformGasAndFitsAShiftedFrontBack) {
  const std::vector<double> radii = {0.3, 0.5, 0.8};
  for (const kernels::KernelName k : {kernels::KernelName::poly6, kernels::KernelName::cubic_spline,
                                      kernels::KernelName::wendland_c4}) {
    const std::vector<double> uniform =
        kernel_smoothed([](double) { return 2.0; }, radii, 0.1, k, 0.4, 2);
    for (const double value : uniform) EXPECT_NEAR(value, 2.0, 1e-6);
  }
  // A step from 3 inside r = 0.5 to 1 outside, smoothed over h = 0.01: half way at the step, up
  // to the sphere's curvature, which tilts the kernel's two halves by about h / r (0.02) of the
  // jump of 2.
  const auto step = [](double r) { return r < 0.5 ? 3.0 : 1.0; };
  const std::vector<double> at_step =
      kernel_smoothed(step, {0.5}, 0.01, kernels::KernelName::cubic_spline, 0.5, 2);
  EXPECT_NEAR(at_step[0], 2.0, 0.02 * 2);
  // and below it: a kernel centred on a sphere's surface holds less of the ball than of the rest.
  EXPECT_LT(at_step[0], 2.0);

  // The front fit: shells sampling 1.5 x (the smoothed step shifted by 0.013, less 1) + 1.
  std::vector<double> grid;
  for (int i = 0; i <= 400; ++i) grid.push_back(0.3 + 0.4 * i / 400.0);
  const std::vector<double> smoothed =
      kernel_smoothed(step, grid, 0.05, kernels::KernelName::cubic_spline, 0.5, 2);
  ShellProfile shells;
  for (double r = 0.31; r < 0.69; r += 0.0037) {
    const std::vector<double> f =
        kernel_smoothed(step, {r - 0.013}, 0.05, kernels::KernelName::cubic_spline, 0.5, 2);
    shells.radius.push_back(r);
    shells.density.push_back(1 + 1.5 * (f[0] - 1));
  }
  const FrontFit fit = fit_front_shift(shells, grid, smoothed, 1.0, 0.35, 0.65, 0.05);
  // Linear interpolation of the model on its grid (spacing 1e-3) bounds the recovered shift.
  EXPECT_NEAR(fit.shift, 0.013, 1e-4);
  EXPECT_NEAR(fit.scale, 1.5, 1e-3);
}

TEST(NohCase, EveryMethodGetsItsChecksAndTheImplosionConserves) {
  // As the Sedov test: n = 9, 10, 11 (2916 to 5324 particles; below n = 9 the plateau's shell,
  // between r_s / 2 and half a post-shock support radius short of r_s = 0.2, holds a particle
  // or two with Wendland C4's 200 neighbours).
  NohSettings tiny;
  tiny.resolutions = {9, 10, 11};
  Context context = context_with(Fault::none);
  const report::Case c = noh_case(context, tiny);
  expect_checks(c, {"shock_front", "wall_heating", "energy", "plateau_rises"});
  const NohRun run = noh_implosion(context, tiny, thesis_hydro_method(), 9, false);
  EXPECT_TRUE(run.reached_end);
  EXPECT_LE(run.energy_error, 5e-3);
  // The centre is wall-heated: at least the plateau's v0^2 / 2.
  EXPECT_GE(run.central_energy, 0.5);
}

bool has_check(const report::Case& c, const std::string& name) {
  return std::any_of(c.checks.begin(), c.checks.end(),
                     [&](const report::Check& check) { return check.name == name; });
}

TEST(GreshoCase, QuickTierPasses) {
  // The quick tier's runs (n = 16, the thesis and the modern methods, to t = 1): the L1 guards
  // and the runs' conservation. (Fault::weak_pressure does not fail them: with 20 % less
  // pressure the vortex contracts a little and rebalances within a sound crossing, 0.13, and
  // its L1 moves by less than the guards' 25 %.)
  Context good = context_with(Fault::none);
  const report::Case ok = gresho_case(good, gresho_settings(Tier::quick));
  EXPECT_TRUE(all_passed(ok)) << failed_checks(ok);
  EXPECT_TRUE(all_passed(conservation_case(good)));
}

TEST(GreshoCase, TwoTinyResolutionsGiveTheConvergenceChecks) {
  // n = 8 and 12 with the cubic spline + switch, to t = 0.2: the per-step check and its data
  // are made (the physics bound is the full run's; here only that the case computes it).
  GreshoSettings tiny;
  tiny.resolutions = {8, 12};
  tiny.methods = {cubic_switch_hydro_method()};
  tiny.end_time = 0.2;
  Context context = context_with(Fault::none);
  const report::Case c = gresho_case(context, tiny);
  ASSERT_TRUE(has_check(c, "cubic_switch_l1_falls_every_step"));
  for (const report::Check& check : c.checks) EXPECT_TRUE(std::isfinite(check.value)) << check.name;
  EXPECT_EQ(c.charts.size(), 4u);
}

TEST(KelvinHelmholtzCase, TinyRunsGiveTheGrowthChecks) {
  // n = 12 and 16, the modern combination with and without conductivity, to t = 0.3: every
  // check is made with a finite value (the bounds are the full run's).
  KelvinHelmholtzSettings tiny = kelvin_helmholtz_settings(Tier::quick);
  tiny.resolutions = {12, 16};
  tiny.methods = {modern_hydro_method(), modern_without_conductivity()};
  tiny.end_time = 0.3;
  tiny.fit_from = 0.1;
  Context context = context_with(Fault::none);
  const report::Case c = kelvin_helmholtz_case(context, tiny);
  ASSERT_TRUE(has_check(c, "modern_growth_against_linear"));
  ASSERT_TRUE(has_check(c, "modern_no_conductivity_growth_against_linear"));
  for (const report::Check& check : c.checks) EXPECT_TRUE(std::isfinite(check.value)) << check.name;
  EXPECT_EQ(c.charts.size(), 4u);
  EXPECT_TRUE(all_passed(conservation_case(context)));
}

// Evrard's collapse at N = 500 against a 400-shell reference: the thesis's SPH and the same
// kernels with alpha = 0.1, a viscosity switch's floor (both constant alpha, so their curves
// are reported against the bound of a lost collapse, not a switch's band). The relaxation's
// drag left on in the run takes energy out: the energy checks see it. (At this resolution 20 %
// too much gravity did not take the curves out of the bound: a faster collapse makes SPH's too
// soft bounce harder, and the curves' error is SPH's resolution.)
TEST(EvrardCase, PassesAndFailsWithTheDragLeftOn) {
  EvrardSettings small;
  small.resolutions = {500};
  small.reference_shells = 400;
  HydroMethod low_alpha = thesis_hydro_method();
  low_alpha.name = "low_alpha";
  low_alpha.hydro.viscosity.alpha = 0.1;
  low_alpha.hydro.viscosity.beta = 0.2;
  small.methods = {thesis_hydro_method(), low_alpha};
  Context good = context_with(Fault::none);
  const report::Case ok = evrard_case(good, small);
  EXPECT_TRUE(all_passed(ok)) << failed_checks(ok);
  EXPECT_TRUE(all_passed(conservation_case(good))) << failed_checks(conservation_case(good));
  Context broken = context_with(Fault::drag_left_on);
  const report::Case bad = evrard_case(broken, small);
  EXPECT_TRUE(check_failed(bad, "thesis_energy_N500"));
  EXPECT_TRUE(check_failed(bad, "low_alpha_energy_N500"));
}

TEST(Registry, HoldsEveryFamilyAndRejectsUnknownNames) {
  const std::vector<std::string> names = case_names();
  for (const char* family : {"kernel", "polytrope", "jeans", "roche", "sod", "sedov", "noh",
                             "gresho", "kelvin", "evrard"})
    EXPECT_TRUE(std::any_of(names.begin(), names.end(),
                            [&](const std::string& n) { return n.find(family) == 0; }))
        << family;
  RunRequest request;
  request.only = {"no_such_case"};
  EXPECT_THROW(run_validation(request), std::invalid_argument);
}

TEST(Registry, JsonAndJUnitOfARealRunParseAndAgree) {
  RunRequest request;
  request.only = {"kernel_consistency"};
  const report::Report result = run_validation(request);
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / "sphlab-test-validation-report";
  std::filesystem::remove_all(folder);
  const report::ReportOutcome outcome = report::write_report(result, folder);
  std::ifstream json_file(outcome.json);
  const nlohmann::json json = nlohmann::json::parse(json_file);
  std::size_t checks = 0, failed = 0;
  for (const auto& c : json.at("cases"))
    for (const auto& check : c.at("checks")) {
      ++checks;
      failed += !check.at("passed").get<bool>();
      EXPECT_TRUE(check.contains("metric") && check.contains("value") &&
                  check.contains("tolerance") && check.contains("seconds"));
    }
  std::stringstream xml;
  xml << std::ifstream(outcome.junit).rdbuf();
  auto count = [&](const std::string& tag) {
    std::size_t n = 0;
    for (std::size_t at = xml.str().find(tag); at != std::string::npos;
         at = xml.str().find(tag, at + 1))
      ++n;
    return n;
  };
  EXPECT_EQ(count("<testcase "), checks);
  EXPECT_EQ(count("<failure"), failed);
  EXPECT_EQ(static_cast<int>(checks), outcome.totals.checks);
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace sphlab::validation
