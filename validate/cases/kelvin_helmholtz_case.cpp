// The Kelvin-Helmholtz instability (McNally, Lyra & Passy 2012, ApJS 201, 18: their box, shear,
// density contrast 2, smoothed layers and seeded mode) in a thin periodic box: the seeded mode's
// amplitude (their eq. 6-9) against time, its fitted growth rate against the linear rate of
// their layer (sim/analytic/shear_layer.hpp: the Rayleigh equation with variable density,
// incompressible), for each compared SPH method and the modern one without artificial
// conductivity.
#include "validate/cases/kelvin_helmholtz_case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "common/constants.hpp"
#include "common/stopwatch.hpp"
#include "sim/analytic/shear_layer.hpp"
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
// y > 3/4, dense gas rho2 = 2 at U2 = -0.5 between, each interface smoothed over L = 0.025 (their
// eq. 1-4), P = 2.5 everywhere, v_y = 0.01 sin(4 pi x). Their box is 1 x 1 with two wavelengths
// of the mode; this one is half as wide, x in [0, 0.5], one wavelength: the same periodic flow at
// half the cost.
constexpr double light = 1, dense = 2, light_speed = 0.5, dense_speed = -0.5, pressure = 2.5;
constexpr double seed_amplitude = 0.01, wavelength = 0.5, width = 0.5, layer_width = 0.025;
constexpr double lower_interface = 0.25;
const double wavenumber = 2 * constants::pi / wavelength;

// One interface's layer, the light gas below (y < 0): the lower interface as it is, the upper
// one mirrored (height_about_interface).
analytic::ShearProfile mcnally_layer() {
  return analytic::mcnally_profile(light, dense, light_speed, dense_speed, layer_width);
}
// The height above the nearer interface, counted into the dense gas: y - 1/4 below the box's
// middle, 3/4 - y above it (the mirror image).
double height_about_interface(double y) {
  return y < 0.5 ? y - lower_interface : 1 - lower_interface - y;
}

// The layer's linear growth rate at the seeded wavelength: 3.02, half the vortex sheet's 5.92
// (k L = 0.31). The two interfaces, one wavelength apart, couple by exp(-2 pi) = 0.2 % in
// the mode's amplitude, which this leaves out.
double layer_growth_rate() {
  static const double rate = analytic::shear_layer_mode(mcnally_layer(), wavenumber).growth_rate;
  return rate;
}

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

// The slope of ln M against t over the fit window (from `from` until M reaches `until` or t
// reaches `latest`), and the window used.
struct Growth {
  double rate = report::not_a_number, start = 0, end = 0;
};
Growth fit_growth(const std::vector<double>& t, const std::vector<double>& m, double from,
                  double until, double latest) {
  std::vector<double> ts, logs;
  for (std::size_t k = 0; k < t.size() && t[k] <= latest + 1e-12; ++k) {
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
    // Long enough for the guards' window.
    s.end_time = s.guard_until;
  }
  return s;
}

KelvinHelmholtzRun kelvin_helmholtz_run(Context& context, const KelvinHelmholtzSettings& settings,
                                        const HydroMethod& method, int cells, bool record) {
  const Stopwatch clock;
  const ThinBox box = thin_box(method, cells, light, 0, 0, width, 1);
  const PhysicsConfig physics = box_physics(method, settings.gamma, box.domain);
  const double mass = box.mass;
  // One lattice over the box, each particle's mass m rho(y) / rho1 (McNally et al.'s rho(y) at
  // one number density: equal masses could only make the jump, by two lattice spacings), v_x =
  // U(y), and the seed.
  Particles gas =
      ic::fill_region(box_region(box, 0, 1, light), mass, method.hydro.smoothing.target_neighbours);
  const analytic::ShearProfile layer = mcnally_layer();
  for (std::size_t i = 0; i < gas.size(); ++i) {
    const double x = gas.position[i].x(), y = gas.position[i].y();
    const double from_interface = height_about_interface(y);
    const double rho = layer.density(from_interface);
    gas.mass[i] = mass * rho / light;
    gas.velocity[i] =
        Vec3(layer.velocity(from_interface), seed_amplitude * std::sin(wavenumber * x), 0);
    // The dense gas (the picture's): the layer's denser half, between the interfaces.
    gas.body[i] = rho > 0.5 * (light + dense) ? 1 : y < 0.5 ? 0 : 2;
  }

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
  run.contrast = dense / light;
  run.linear_rate = layer_growth_rate();
  run.particles = sim.gas().size();
  run.steps = result.steps;
  run.reached_end = result.stable() && std::abs(sim.time() - settings.end_time) < 1e-12;
  const Growth g =
      fit_growth(run.t, run.amplitude, settings.fit_from, settings.fit_until, settings.end_time);
  run.growth_rate = run.reached_end ? g.rate : report::not_a_number;
  const Growth guard =
      fit_growth(run.t, run.amplitude, settings.fit_from, settings.fit_until, settings.guard_until);
  run.guard_rate = run.reached_end ? guard.rate : report::not_a_number;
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
const std::map<std::string, double> written_rate = {{"thesis", 2.569},
                                                    {"cubic_switch", 0.715},
                                                    {"modern", 1.990},
                                                    {"modern_no_conductivity", 1.924}};

}  // namespace

report::Case kelvin_helmholtz_case(Context& context, const KelvinHelmholtzSettings& settings) {
  report::Case c;
  c.name = "kelvin_helmholtz";
  c.description = fmt::format(
      "The Kelvin-Helmholtz instability in McNally, Lyra & Passy (2012)'s setup: light gas "
      "rho = 1 at v_x = +0.5 in y < 1/4 and y > 3/4, dense gas rho = 2 at v_x = -0.5 between, "
      "both rho and v_x relaxing to the mean at each interface as exp(-|y - y_i| / L) with L = "
      "{:g} (their eq. 1-4), P = 2.5, gamma = {:.4g}, seeded with v_y = 0.01 sin(4 pi x). A "
      "periodic box x in [0, 0.5] (one wavelength; McNally's is two wavelengths wide), y in [0, "
      "1], a few lattice cells deep in z; one close-packed (fcc) lattice of n cells per unit "
      "over the box, each particle's mass m rho(y) / rho1; global KDK leapfrog at C = 0.3. The "
      "mode amplitude M(t) is McNally et al.'s (eq. 6-9, each particle weighted by its volume m "
      "/ rho), sampled every {:g} to t = {:g}; its growth rate is the slope of ln M from t = {:g} "
      "until M reaches {:g}, against the linear rate of the layer, sigma = {:.3f} for k = 4 pi: "
      "k Im c of the unstable root of the Rayleigh equation with variable density, "
      "(rho ((U - c) phi' - U' phi))' = k^2 rho (U - c) phi (sim/analytic/shear_layer.hpp; "
      "incompressible, the shear's Mach number here being 0.5 of the light gas's sound speed), "
      "half the vortex sheet's k dv sqrt(rho1 rho2) / (rho1 + rho2) = {:.2f} (Chandrasekhar "
      "1961) at k L = {:.2f}. The methods: {}.",
      layer_width, settings.gamma, settings.sample_interval, settings.end_time, settings.fit_from,
      settings.fit_until, layer_growth_rate(),
      analytic::vortex_sheet_rate(light, dense, light_speed - dense_speed, wavenumber),
      wavenumber * layer_width, method_list(settings.methods));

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
           .metric = fmt::format("fitted growth rate, {} at n = {} ({} particles), t = {:g} to "
                                 "{:g} at the latest",
                                 method.label, coarsest.cells, coarsest.particles,
                                 settings.fit_from, settings.guard_until),
           .value = coarsest.guard_rate,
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
                     "rate of McNally et al.'s layer (compressibility, at the shear's Mach "
                     "number of 0.5, lowers it by a few per cent; SPH's kernel widens the layer "
                     "it resolves, and lowers the rate, the less the layer is resolved)",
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
  rates.caption =
      "1 is the linear rate of McNally et al.'s layer; the target band for the modern "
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
