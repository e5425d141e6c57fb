// The Sedov-Taylor blast wave (Sedov 1959; Taylor 1950) against its similarity solution
// (sim/analytic/sedov.hpp): the shock radius against R(t) = xi0 (E t^2 / rho)^(1/5) and the L1
// norm of the density profile rho(r) at several resolutions, for every compared hydro method.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "common/constants.hpp"
#include "sim/analytic/sedov.hpp"
#include "sim/ic/region.hpp"
#include "validate/cases/cases.hpp"
#include "validate/cases/checks.hpp"
#include "validate/cases/conservation.hpp"
#include "validate/cases/measures.hpp"
#include "validate/cases/radial.hpp"

namespace sphlab::validation {

namespace {

// The blast (as scenes/tests/sedov_taylor.toml): E = 1 into gas of rho = 1 at rest in a periodic
// unit box centred on the origin. The background pressure is 1e-5: the similarity solution
// assumes a cold gas, and at t = 0.05 the blast's pressure behind the shock (~ 0.1) is 1e4 times
// it, so the counter-pressure changes R by far less than the resolution resolves (Sedov's own
// correction is of order P0 / P_shock).
constexpr double blast_energy = 1, ambient_density = 1, ambient_pressure = 1e-5;
constexpr double half_side = 0.5;
// The particles within this multiple of the exact shock radius count in L1: the blast and the
// undisturbed gas ahead of it into which SPH smears the front (about one support radius).
constexpr double l1_reach = 1.25;

}  // namespace

SedovSettings sedov_settings(Tier tier) {
  return cube_settings<SedovSettings>(tier);
}

SedovRun sedov_blast(Context& context, const SedovSettings& settings, const HydroMethod& method,
                     int cells, bool record) {
  const Stopwatch clock;
  CubeStart start = cube_start(
      gas_cube(settings, half_side, ambient_density, ambient_pressure, cells), method,
      [&](ic::RegionSpec& region) {
        region.blast = ic::BlastDeposit{Vec3::Zero(), blast_energy, settings.blast_particles};
      });
  const PhysicsConfig& physics = start.physics;
  const double mass = start.mass;
  Simulation sim(physics, std::move(start.gas), {});
  sim.initialise(true);
  const DriveOutcome result =
      advance(sim, settings.end_time, settings.end_time, [](const Simulation&) { return true; });

  const analytic::SedovTaylor exact(settings.gamma);
  SedovRun run;
  run.cells = cells;
  run.spacing = std::cbrt(mass / ambient_density);
  run.particles = sim.gas().size();
  run.steps = result.steps;
  run.reached_end = result.stable() && std::abs(sim.time() - settings.end_time) < 1e-12;
  run.energy_error = conservation_errors(result.first, result.last).energy;
  const double t = sim.time();
  run.exact_radius = exact.shock_radius(blast_energy, ambient_density, t);
  const RadialSamples samples = radial_samples(sim.gas(), Vec3::Zero());
  const ShellProfile shells = shell_means(samples, 0.5 * run.spacing, half_side);
  run.peak_density = *std::max_element(shells.density.begin(), shells.density.end());
  run.peak_radius = peak_radius(shells);
  // The shock where the SPH profile's front lies against the exact profile as SPH's density sum
  // would see it: the exact density convolved with the method's kernel at the front's own
  // support radius (the mean h of the particles within 10 % of R). SPH's density is that
  // convolution of the particles' mass, so a shift between the two is the front's position
  // error; the raw profile's peak is not (the convolution alone puts it 4 % inside R at n =
  // 20, where the exact profile piles its mass up behind the jump).
  double h_sum = 0;
  std::size_t h_count = 0;
  const Particles& gas = sim.gas();
  for (std::size_t i = 0; i < gas.size(); ++i)
    if (std::abs(gas.position[i].norm() / run.exact_radius - 1) < 0.1)
      h_sum += gas.smoothing_length[i], ++h_count;
  run.front_smoothing = h_count > 0 ? h_sum / static_cast<double>(h_count) : report::not_a_number;
  const double R = run.exact_radius;
  std::vector<double> exact_density;  // the similarity profile at R k / 2000, k = 0 .. 2000
  for (int k = 0; k <= 2000; ++k) {
    exact_density.push_back(
        exact.state(std::nextafter(R * k / 2000.0, 0.0), t, blast_energy, ambient_density).density);
  }
  const auto exact_at = [&](double r) {
    if (r >= R) return ambient_density;
    const double at = r / R * 2000;
    const auto i = static_cast<std::size_t>(at);
    return exact_density[i] +
           (at - static_cast<double>(i)) * (exact_density[i + 1] - exact_density[i]);
  };
  std::vector<double> grid;
  for (int k = 0; k <= 400; ++k) grid.push_back(R * (0.5 + k / 400.0));
  const std::vector<double> smoothed = kernel_smoothed(exact_at, grid, run.front_smoothing,
                                                       method.hydro.kernels.density, R, half_side);
  run.smoothed_peak_radius = grid[static_cast<std::size_t>(
      std::max_element(smoothed.begin(), smoothed.end()) - smoothed.begin())];
  const FrontFit front = fit_front_shift(shells, grid, smoothed, ambient_density, 0.75 * R,
                                         R + 1.5 * run.front_smoothing, 0.2 * R);
  run.shock_radius = R + front.shift;
  run.front_scale = front.scale;
  const double g = settings.gamma;
  const double reach = l1_reach * run.exact_radius;
  const auto at = [&](double r) { return exact.state(r, t, blast_energy, ambient_density); };
  run.l1_density = l1_norm(
      samples, samples.density, reach, [&](double r) { return at(r).density; },
      ambient_density * (g + 1) / (g - 1));
  // v and P at the shock, their largest values: 2 / (g + 1) dR/dt and 2 / (g + 1) rho dR/dt^2.
  const double shock_speed = 0.4 * run.exact_radius / t;
  run.l1_velocity = l1_norm(
      samples, samples.velocity, reach, [&](double r) { return at(r).velocity; },
      2 / (g + 1) * shock_speed);
  run.l1_pressure = l1_norm(
      samples, samples.pressure, reach, [&](double r) { return at(r).pressure; },
      2 / (g + 1) * ambient_density * shock_speed * shock_speed);
  run.radius = samples.radius;
  run.density = samples.density;
  run.seconds = clock.seconds();
  if (record)
    context.record(conservation_record(
        "sedov_taylor", fmt::format("{}_n{}", method.name, cells),
        fmt::format("Sedov-Taylor blast, {} lattice cells per side, {} particles, to t = {:.3g}",
                    cells, run.particles, t),
        physics, result));
  return run;
}

report::Case sedov_case(Context& context, const SedovSettings& settings) {
  report::Case c;
  c.name = "sedov_taylor";
  const analytic::SedovTaylor exact(settings.gamma);
  const double t = settings.end_time, g = settings.gamma;
  const double exact_radius = exact.shock_radius(blast_energy, ambient_density, t);
  c.description = fmt::format(
      "The Sedov-Taylor blast wave in 3D: energy E = {:g} put at t = 0 into the {} particles "
      "nearest the centre of a periodic unit box of gas at rest (rho = {:g}, P = {:g}, gamma = "
      "{:.4g}), shared by the M4 cubic spline's weight of their distance (ic/blast.hpp, after "
      "Phantom's Sedov setup), on {} lattices of n^3 cells. Compared at t = {:g} with Sedov's "
      "similarity solution (Landau & Lifshitz, Fluid Mechanics §106; sim/analytic/sedov.hpp): "
      "xi0 = {:.4f} for this gamma (1.0328 for gamma = 1.4), so the shock stands at R = xi0 (E "
      "t^2 / rho)^(1/5) = {:.4f}, {:.2f} inside the faces (the periodic images' blasts never "
      "meet); behind it rho jumps to (gamma + 1) / (gamma - 1) rho = {:.1f}. The measured shock "
      "radius is R plus the shift that best fits (least squares, with a free scale of the "
      "excess over the ambient density) the density in shells half a lattice spacing thick, "
      "from 0.75 R to R + 1.5 h, to the exact profile convolved with the method's kernel at the "
      "front's mean support radius h: SPH's density is that convolution of the particles' "
      "mass, so the shift is where SPH has the front, and the raw profile's peak, which the "
      "convolution alone moves inside R, is not. L1 as SPLASH defines it: the mean over the "
      "particles within {:.2f} R "
      "of |rho - rho_exact(r)|, over the post-shock {:.1f}. Every compared hydro method "
      "(validate/cases/hydro_methods.hpp), KDK leapfrog at C = {:g} with global steps.",
      blast_energy, settings.blast_particles, ambient_density, ambient_pressure, g,
      settings.lattice == ic::Lattice::fcc ? "close-packed (fcc)" : "cubic", t, exact.xi0(),
      exact_radius, half_side - exact_radius, (g + 1) / (g - 1), l1_reach, (g + 1) / (g - 1),
      settings.courant);

  report::Chart profile{
      fmt::format("Density against radius at t = {:g}", t), "r", "rho", false, false, {}, ""};
  report::Chart convergence{"L1(rho) against particle spacing",
                            "spacing (m / rho)^(1/3)",
                            fmt::format("L1(rho) at t = {:g}", t),
                            true,
                            true,
                            {},
                            ""};
  report::Chart radius_chart{"Shock radius error against particle spacing",
                             "spacing (m / rho)^(1/3)",
                             "|R_measured / R(t) - 1|",
                             true,
                             true,
                             {},
                             ""};
  report::Chart other_norms{"L1(v) and L1(P) against particle spacing",
                            "spacing (m / rho)^(1/3)",
                            fmt::format("L1 at t = {:g}", t),
                            true,
                            true,
                            {},
                            ""};
  std::vector<MethodCost> costs;
  std::string convergence_caption;
  const bool full = settings.resolutions.size() >= 3;
  for (const HydroMethod& method : settings.methods) {
    std::vector<SedovRun> runs;
    for (const int cells : settings.resolutions)
      runs.push_back(sedov_blast(context, settings, method, cells, true));
    const SedovRun& finest = runs.back();
    MethodCost cost{method.label, {}, {}, {}};
    std::vector<double> spacing, l1, l1_v, l1_p, radius_error;
    for (const SedovRun& r : runs) {
      cost.cells.push_back(r.cells);
      cost.seconds.push_back(r.seconds);
      cost.l1.push_back(r.l1_pressure);
      spacing.push_back(r.spacing);
      l1.push_back(r.l1_density);
      l1_v.push_back(r.l1_velocity);
      l1_p.push_back(r.l1_pressure);
      radius_error.push_back(std::abs(r.shock_radius / r.exact_radius - 1));
    }
    costs.push_back(cost);
    convergence.series.push_back(points(method.name, spacing, l1));
    radius_chart.series.push_back(points(method.name, spacing, radius_error));
    other_norms.series.push_back(points(method.name + " L1(v)", spacing, l1_v));
    other_norms.series.push_back(points(method.name + " L1(P)", spacing, l1_p));
    profile.series.push_back(thinned(fmt::format("{}, n = {}", method.name, finest.cells),
                                     finest.radius, finest.density, INFINITY));

    // The shock radius at the finest resolution: the 3 % in the full run; at the quick
    // run's few particles, half the ambient gas's support radius, as SPH locates nothing finer.
    const double support =
        std::cbrt(3 * method.hydro.smoothing.target_neighbours / (4 * constants::pi)) *
        finest.spacing;
    const double tolerance = full ? 0.03 : 0.5 * support / finest.exact_radius;
    c.checks.push_back(make_check(
        {.name = fmt::format("{}_shock_radius", method.name),
         .metric = fmt::format("shock radius over R(t) = xi0 (E t^2 / rho)^(1/5) at t = {:g}, "
                               "{} at n = {} ({} particles)",
                               t, method.label, finest.cells, finest.particles),
         .value = finest.shock_radius / finest.exact_radius,
         .comparison = report::Comparison::within,
         .tolerance = tolerance,
         .expected = 1,
         .reason = full ? "issue 17's target at the full run's highest resolution (3 %)"
                        : fmt::format("half the ambient support radius ({:.3f}) over R: SPH "
                                      "places a front no finer than its kernel at n = {}",
                                      support, finest.cells),
         .verdict = fmt::format(
             "R = {:.4f} against {:.4f} ({:+.1f} %), the front fitted to the exact profile "
             "smoothed at h = {:.4f} (scale {:.2f}); the shells' peak density {:.2f} of the exact "
             "{:.1f}, at {:.4f}, where the smoothed exact profile peaks at {:.4f}.",
             finest.shock_radius, finest.exact_radius,
             100 * (finest.shock_radius / finest.exact_radius - 1), finest.front_smoothing,
             finest.front_scale, finest.peak_density, (g + 1) / (g - 1), finest.peak_radius,
             finest.smoothed_peak_radius),
         .seconds = finest.seconds,
         .noise = 0.1}));
    c.checks.push_back(
        energy_check(method, finest.cells, t, finest.energy_error,
                     "the viscous heating must return the kinetic energy the shock takes"));
    if (!full) continue;

    // The convergence: L1(P) falling at every step, at an order; L1(rho) reported (below).
    const auto steps_of = [&](const std::vector<double>& norm, bool& falls) {
      std::string text;
      falls = true;
      for (std::size_t k = 0; k < runs.size(); ++k) {
        if (k > 0) falls = falls && norm[k] < norm[k - 1];
        text += fmt::format("{}{:.4f} (n = {})", k > 0 ? ", " : "", norm[k], runs[k].cells);
      }
      return text;
    };
    bool p_falls = false, rho_falls = false;
    const std::string p_steps = steps_of(l1_p, p_falls), rho_steps = steps_of(l1, rho_falls);
    const double order = log_log_slope(spacing, l1), p_order = log_log_slope(spacing, l1_p);
    c.checks.push_back(make_check(
        {.name = fmt::format("{}_l1_P_order", method.name),
         .metric = fmt::format("convergence order of L1(P) within {:.2f} R in the spacing, {}, "
                               "n = {} to {}",
                               l1_reach, method.label, runs.front().cells, finest.cells),
         .value = p_falls ? p_order : std::min(p_order, 0.0),
         .comparison = report::Comparison::at_least,
         .tolerance = 0.2,
         .reason = "the blast's profile converging with resolution: L1(P) falls at every step "
                   "(else the value is cut to 0) at an order of at least 0.2 in the spacing, "
                   "clear of a flat line by more than the runs' scatter (a shock captured at "
                   "first order would reach 1); the pressure, not the density, because the "
                   "pressure behind the shock is broad (it falls to its core value, 0.306 of "
                   "the shock's, over the whole blast) while the density's shell is thinner "
                   "than the kernel at these resolutions (the L1(rho) check says why)",
         .verdict = fmt::format("{}: L1(P) {}: order {:.2f}; L1(v) order {:.2f}; R {:.1f} % off "
                                "at n = {} in {:.1f} s.",
                                method.name, p_steps, p_order, log_log_slope(spacing, l1_v),
                                100 * radius_error.back(), finest.cells, finest.seconds),
         .seconds = 0,
         .noise = 0.2}));
    c.checks.back().plot_data = {points(method.name + " L1(P)", spacing, l1_p)};
    c.checks.push_back(make_check(
        {.name = fmt::format("{}_l1_rho_order", method.name),
         .metric = fmt::format("convergence order of L1(rho) within {:.2f} R in the spacing, {}, "
                               "n = {} to {} (reported)",
                               l1_reach, method.label, runs.front().cells, finest.cells),
         .value = order,
         .comparison = report::Comparison::at_least,
         .tolerance = -0.3,
         .reason = "reported, not a target at these resolutions: the exact shell, where rho "
                   "is above half its jump of 4, is 0.064 R = 0.022 thick, under a third of a "
                   "support radius (0.075 for 57 neighbours at n = 20), so SPH's density spreads "
                   "the shell's mass over a kernel whatever the resolution: the peak rises and "
                   "the error moves from behind the shock to ahead of it, and L1(rho) stays "
                   "near 0.1 until h nears the shell's thickness (n ~ 100 and more); the bound "
                   "catches an L1 that grows faster than that measured (order -0.17 at worst)",
         .verdict = fmt::format("{}: L1(rho) {}: order {:.2f}{}.", method.name, rho_steps, order,
                                rho_falls ? ", falling at every step" : ", not yet falling"),
         .seconds = 0,
         .noise = 0.3}));
    c.checks.back().plot_data = {points(method.name + " L1(rho)", spacing, l1)};
    convergence_caption += fmt::format("{}: order {:.2f}. ", method.name, order);
  }

  std::vector<double> rs, rho;
  for (int k = 0; k <= 1000; ++k) {
    rs.push_back(half_side * k / 1000.0);
    rho.push_back(exact.state(rs.back(), t, blast_energy, ambient_density).density);
  }
  profile.series.push_back(line("similarity solution (Sedov)", rs, rho));
  profile.caption = fmt::format(
      "Every particle's density against its distance from the blast at the finest resolution: "
      "the shell behind the shock at R = {:.3f} and the near-empty hot core; SPH spreads the "
      "jump over a support radius and so lowers the shell's peak below {:.0f}.",
      exact_radius, (g + 1) / (g - 1));
  convergence.caption =
      convergence_caption.empty()
          ? "One resolution per method (--quick): no order."
          : "L1(rho) of every method against the lattice spacing. " + convergence_caption;
  other_norms.caption =
      "The pressure's and the velocity's L1 norms (over the same particles, each over its value "
      "just behind the shock): the broad profiles that converge at these resolutions.";
  radius_chart.caption = fmt::format(
      "The measured shock radius's relative error (the front's half-rise point against R(t) = "
      "xi0 (E t^2/rho)^(1/5), xi0 = {:.4f}); the full run's target is 3 % at its finest "
      "resolution.",
      exact.xi0());
  c.charts = {profile, convergence, other_norms, radius_chart,
              speed_accuracy_chart("Sedov-Taylor", fmt::format("L1(P) at t = {:g}", t), costs)};
  c.charts.back().caption +=
      " L1(P), the norm that converges at these resolutions (L1(rho) is held by the kernel's "
      "width against the thin shell: the L1(rho) checks).";
  return c;
}

}  // namespace sphlab::validation
