// The Kelvin-Helmholtz instability (McNally, Lyra & Passy 2012, ApJS 201, 18: their box, shear,
// density contrast 2 and seeded mode, with a sharp interface) in a thin periodic box: the seeded
// mode's amplitude (their eq. 6-9) against time, its fitted growth rate against the linear
// rate of a vortex sheet, sigma = k dv sqrt(rho1 rho2) / (rho1 + rho2) (Chandrasekhar 1961,
// ch. XI, the incompressible limit), for each compared SPH method and the modern one without
// artificial conductivity.
#include "validate/cases/kelvin_helmholtz_case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "common/constants.hpp"
#include "common/stopwatch.hpp"
#include "sim/ic/region.hpp"
#include "sim/run/simulation.hpp"
#include "validate/cases/box_runs.hpp"
#include "validate/cases/checks.hpp"
#include "validate/cases/conservation.hpp"
#include "validate/cases/drive.hpp"
#include "validate/cases/measures.hpp"

namespace sphlab::validation {

namespace {

// McNally et al. (2012), section 2: light gas rho1 = 1 moving at U1 = +0.5 in y < 1/4 and
// y > 3/4, dense gas rho2 = 2 at U2 = -0.5 between, P = 2.5 everywhere, v_y = 0.01 sin(4 pi x).
// Their box is 1 x 1 with two wavelengths of the mode; this one is half as wide, x in [0, 0.5],
// one wavelength: the same periodic flow at half the cost.
constexpr double light = 1, dense = 2, light_speed = 0.5, dense_speed = -0.5, pressure = 2.5;
constexpr double seed_amplitude = 0.01, wavelength = 0.5, width = 0.5;
constexpr double lower_interface = 0.25, upper_interface = 0.75;
const double wavenumber = 2 * constants::pi / wavelength;

// McNally et al.'s eq. (6)-(9), each particle weighted by its volume m / rho (their cells'
// volumes): the sine and cosine parts of v_y in the mode, weighted by exp(-k |y - interface|)
// about each interface, M = 2 sqrt(s^2 + c^2) / d.
double mode_amplitude(const Particles& gas) {
  double s = 0, c = 0, d = 0;
  for (std::size_t i = 0; i < gas.size(); ++i) {
    const double x = gas.position[i].x(), y = gas.position[i].y();
    const double volume = gas.mass[i] / gas.density[i];
    const double distance = y < 0.5 ? std::abs(y - lower_interface) : std::abs(1 - y - lower_interface);
    const double weight = std::exp(-wavenumber * distance) * volume;
    s += gas.velocity[i].y() * std::sin(wavenumber * x) * weight;
    c += gas.velocity[i].y() * std::cos(wavenumber * x) * weight;
    d += weight;
  }
  return 2 * std::sqrt(s * s + c * c) / d;
}

// The slope of ln M against t over the fit window, and the window used.
struct Growth {
  double rate = report::not_a_number, start = 0, end = 0;
};
Growth fit_growth(const std::vector<double>& t, const std::vector<double>& m, double from,
                  double until) {
  std::vector<double> ts, logs;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < from - 1e-12) continue;
    ts.push_back(t[k]);
    logs.push_back(std::log(m[k]));
    if (m[k] >= until) break;
  }
  Growth g;
  if (ts.size() < 3) return g;
  double mt = 0, ml = 0;
  for (std::size_t k = 0; k < ts.size(); ++k) {
    mt += ts[k];
    ml += logs[k];
  }
  mt /= static_cast<double>(ts.size());
  ml /= static_cast<double>(ts.size());
  double num = 0, den = 0;
  for (std::size_t k = 0; k < ts.size(); ++k) {
    num += (ts[k] - mt) * (logs[k] - ml);
    den += (ts[k] - mt) * (ts[k] - mt);
  }
  g.rate = num / den;
  g.start = ts.front();
  g.end = ts.back();
  return g;
}

}  // namespace

KelvinHelmholtzSettings kelvin_helmholtz_settings(Tier tier) {
  KelvinHelmholtzSettings s;
  s.methods = compared_hydro_methods();
  s.methods.push_back(modern_without_conductivity());
  if (tier == Tier::quick) {
    s.resolutions = {24};
    s.methods = {thesis_hydro_method(), modern_hydro_method()};
  }
  return s;
}

KelvinHelmholtzRun kelvin_helmholtz_run(Context& context, const KelvinHelmholtzSettings& settings,
                                        const HydroMethod& method, int cells, bool record) {
  const Stopwatch clock;
  const ThinBox box = thin_box(method, cells, light, 0, 0, width, 1);
  const PhysicsConfig physics = box_physics(method, settings.gamma, box.domain);
  const double mass = box.mass;
  Particles gas;
  double realised_light = 0, realised_dense = 0;
  const auto add = [&](double y_lo, double y_hi, double rho, double u_x, std::uint16_t body) {
    ic::RegionSpec r = box_region(box, y_lo, y_hi, rho);
    r.internal_energy = pressure / ((settings.gamma - 1) * rho);
    r.velocity = ic::SeededShear{Vec3(u_x, 0, 0), seed_amplitude, wavelength};
    r.body = body;
    (rho == light ? realised_light : realised_dense) =
        ic::fit_lattice(r, mass).realised_density(mass);
    gas.append(ic::fill_region(r, mass, method.hydro.smoothing.target_neighbours));
  };
  add(0, lower_interface, light, light_speed, 0);
  add(lower_interface, upper_interface, dense, dense_speed, 1);
  add(upper_interface, 1, light, light_speed, 2);

  Simulation sim(physics, std::move(gas), {});
  sim.initialise(true);
  // Pressure equilibrium in SPH's own terms: each particle's u from its SPH density, u = P /
  // ((gamma - 1) rho_i), so that P = 2.5 on every particle. With each side's u kept to the jump,
  // the density that SPH smooths over a kernel width across it gives the light particles there
  // up to 40 % too much pressure and the dense ones too little: a blast along the interface at
  // the start, whose noise buries the seeded mode (the jump McNally et al. smooth away with
  // their layer of width 0.025, which equal-mass lattices cannot make).
  Particles& settled = sim.gas();
  for (std::size_t i = 0; i < settled.size(); ++i)
    settled.internal_energy[i] = pressure / ((settings.gamma - 1) * settled.density[i]);
  sim.initialise(true);
  KelvinHelmholtzRun run;
  const DriveOutcome result =
      advance(sim, settings.end_time, settings.sample_interval, [&](const Simulation& s) {
        run.t.push_back(s.time());
        run.amplitude.push_back(mode_amplitude(s.gas()));
        return true;
      });
  run.method = method.name;
  run.cells = cells;
  run.spacing = std::cbrt(mass / light);
  run.contrast = realised_dense / realised_light;
  run.linear_rate = wavenumber * (light_speed - dense_speed) * std::sqrt(run.contrast) /
                    (1 + run.contrast);
  run.particles = sim.gas().size();
  run.steps = result.steps;
  run.reached_end = result.stable() && std::abs(sim.time() - settings.end_time) < 1e-12;
  const Growth g = fit_growth(run.t, run.amplitude, settings.fit_from, settings.fit_until);
  run.growth_rate = run.reached_end ? g.rate : report::not_a_number;
  run.fit_start = g.start;
  run.fit_end = g.end;
  // The dense gas at the end, one z layer of it (the lowest cell's), for the picture.
  const Particles& p = sim.gas();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.body[i] == 1 &&
        p.position[i].z() < box.domain.origin.z() + box.cell * std::cbrt(light / dense))
      run.x.push_back(p.position[i].x()), run.y.push_back(p.position[i].y());
  run.seconds = clock.seconds();
  if (record)
    context.record(conservation_record(
        "kelvin_helmholtz", fmt::format("{}_n{}", method.name, cells),
        fmt::format("Kelvin-Helmholtz, {} lattice cells per unit of the light gas, {} particles, "
                    "{}, to t = {:.3g}",
                    cells, run.particles, method.label, sim.time()),
        physics, result));
  return run;
}

namespace {

// Fitted growth rates at the coarsest resolution (n = 24), measured when the case or its method
// last changed: guards against a change, since one resolution has no bound of its own.
const std::map<std::string, double> written_rate = {{"thesis", 2.890},
                                                    {"cubic_switch", 2.447},
                                                    {"modern", 3.345},
                                                    {"modern_no_conductivity", 2.896}};

}  // namespace

report::Case kelvin_helmholtz_case(Context& context, const KelvinHelmholtzSettings& settings) {
  report::Case c;
  c.name = "kelvin_helmholtz";
  c.description = fmt::format(
      "The Kelvin-Helmholtz instability in McNally, Lyra & Passy (2012)'s setup with a sharp "
      "interface: light gas rho = 1 at v_x = +0.5 in y < 1/4 and y > 3/4, dense gas rho = 2 at "
      "v_x = -0.5 between, P = 2.5, gamma = {:.4g}, seeded with v_y = 0.01 sin(4 pi x). A "
      "periodic box x in [0, 0.5] (one wavelength; McNally's is two wavelengths wide), y in [0, "
      "1], a few lattice cells deep in z; equal-mass particles on close-packed (fcc) lattices, n "
      "cells per unit in the light gas and 2^(1/3) times as many in the dense; global KDK "
      "leapfrog at C = 0.3. The mode amplitude M(t) is McNally et al.'s (eq. 6-9, each particle "
      "weighted by its volume m / rho), sampled every {:g}; its growth rate is the slope of ln M "
      "from t = {:g} until M reaches {:g}, against the linear rate of a vortex sheet, sigma = k "
      "dv sqrt(rho1 rho2) / (rho1 + rho2) = 5.92 for k = 4 pi, dv = 1 and the contrast 2 "
      "(Chandrasekhar 1961, incompressible; the shear's Mach number here is 0.5 of the light "
      "gas's sound speed, which lowers it by a few per cent). The methods: {}.",
      settings.gamma, settings.sample_interval, settings.fit_from, settings.fit_until,
      method_list(settings.methods));

  report::Chart amplitude{"Mode amplitude M(t), finest resolution", "t", "M (McNally eq. 9)",
                          false, true, {}, ""};
  report::Chart rates{"Fitted growth rate against particle spacing", "spacing (m / rho1)^(1/3)",
                      "growth rate / linear rate", true, false, {}, ""};
  report::Chart picture{"The dense gas at the end, finest resolution (one z layer)", "x", "y",
                        false, false, {}, ""};
  std::vector<MethodPoint> speed;
  std::map<std::string, KelvinHelmholtzRun> finest_of;
  double linear_rate = 0;
  for (const HydroMethod& method : settings.methods) {
    std::vector<KelvinHelmholtzRun> runs;
    for (const int cells : settings.resolutions)
      runs.push_back(kelvin_helmholtz_run(context, settings, method, cells, true));
    std::vector<double> spacing, ratio;
    std::string listed;
    for (const KelvinHelmholtzRun& r : runs) {
      spacing.push_back(r.spacing);
      ratio.push_back(r.growth_rate / r.linear_rate);
      speed.push_back({method.name, r.seconds, std::abs(r.growth_rate / r.linear_rate - 1)});
      listed += fmt::format("{}{:.2f} ({:.0f} % of linear; n = {}, {} particles, {:.1f} s)",
                            listed.empty() ? "" : ", ", r.growth_rate,
                            100 * r.growth_rate / r.linear_rate, r.cells, r.particles, r.seconds);
    }
    const KelvinHelmholtzRun& coarsest = runs.front();
    const KelvinHelmholtzRun& finest = runs.back();
    finest_of[method.name] = finest;
    linear_rate = finest.linear_rate;
    rates.series.push_back(points(method.name, spacing, ratio));
    amplitude.series.push_back(line(method.name, finest.t, finest.amplitude));
    if (method.name == "modern" || method.name == "thesis")
      picture.series.push_back(points(method.name, finest.x, finest.y));

    const auto guard = written_rate.find(method.name);
    if (guard != written_rate.end() && coarsest.cells == 24)
      c.checks.push_back(make_check(
          {.name = fmt::format("{}_growth_n{}", method.name, coarsest.cells),
           .metric = fmt::format("fitted growth rate, {} at n = {} ({} particles)", method.label,
                                 coarsest.cells, coarsest.particles),
           .value = coarsest.growth_rate,
           .comparison = report::Comparison::within,
           .tolerance = 0.25 * guard->second,
           .expected = guard->second,
           .reason = fmt::format(
               "a guard, not a physics bound: {:.3f} measured when the case "
               "or its method was last changed (18 Dec 2026), +- 25 %; the finest resolution's "
               "rate against linear theory is the physics",
               guard->second),
           .verdict = fmt::format("{}: growth rate {}.", method.label, listed),
           .seconds = coarsest.seconds,
           .noise = 0.1}));
    if (runs.size() < 2) continue;
    // The modern combination against issue 17's target; the others against growth at all (a
    // method under which the seeded mode decays fails), their rates in the verdicts.
    const bool target = method.name == "modern";
    const std::string metric_window =
        fmt::format("{} at n = {} (fitted over t = {:.2f} to {:.2f})", method.label,
                    finest.cells, finest.fit_start, finest.fit_end);
    if (target)
      c.checks.push_back(make_check(
          {.name = fmt::format("{}_growth_against_linear", method.name),
           .metric = fmt::format("fitted growth rate over the linear rate ({:.2f}) minus 1, {}",
                                 finest.linear_rate, metric_window),
           .value = finest.growth_rate / finest.linear_rate - 1,
           .comparison = report::Comparison::within,
           .tolerance = 0.25,
           .expected = 0,
           .reason = "issue 17's target for the modern combination: within 25 % of the linear "
                     "rate of a vortex sheet (the shear's Mach number, 0.5 of the light gas's "
                     "sound speed, lowers it by a few per cent; the layer SPH smooths over a "
                     "kernel width lowers it by more, the less the wavelength is resolved)",
           .verdict = fmt::format("{}: growth rate {}.", method.label, listed),
           .seconds = 0,
           .noise = 0.1}));
    else
      c.checks.push_back(make_check(
          {.name = fmt::format("{}_growth_against_linear", method.name),
           .metric = fmt::format("fitted growth rate over the linear rate ({:.2f}), {}",
                                 finest.linear_rate, metric_window),
           .value = finest.growth_rate / finest.linear_rate,
           .comparison = report::Comparison::at_least,
           .tolerance = 0,
           .reason = "for comparison with the modern combination: the mode must grow at all",
           .verdict = fmt::format("{}: growth rate {}.", method.label, listed),
           .seconds = 0,
           .noise = 0.1}));
    c.checks.back().plot_data = {points(fmt::format("{} rate / linear", method.name), spacing, ratio)};
  }

  if (!amplitude.series.empty() && linear_rate > 0) {
    // The linear rate through M = 0.01 at t = fit_from, for the eye.
    const double t0 = settings.fit_from, t1 = settings.end_time;
    const double m0 = seed_amplitude;
    amplitude.series.push_back(line(fmt::format("linear theory, sigma = {:.2f}", linear_rate),
                                    {t0, t1}, {m0, m0 * std::exp(linear_rate * (t1 - t0))}));
  }
  amplitude.caption =
      "The seeded mode's amplitude: after a short rearrangement it grows exponentially at the "
      "slope of the linear-theory line until it saturates near M ~ 0.1-0.3; a method that damps "
      "the shear (constant alpha) or holds the interface with a spurious surface tension (no "
      "conductivity) grows more slowly.";
  rates.caption = "1 is linear theory's vortex-sheet rate; the target band for the modern "
                  "combination is 0.75 to 1.25.";
  picture.caption =
      "Where the dense gas ended up: rolled into a Kelvin-Helmholtz billow where the instability "
      "grew, a wavy or flat band where it did not.";
  c.charts = {amplitude, rates, picture,
              speed_accuracy_chart("Speed against accuracy: growth-rate error against wall time",
                                   "|growth rate / linear - 1|", speed,
                                   "Each method's runs at the resolutions above: further left is "
                                   "cheaper, lower is closer to linear theory.")};
  return c;
}

}  // namespace sphlab::validation
