// Gresho & Chan (1990)'s vortex in a thin periodic box: L1 of v_phi at t = 1 at several
// resolutions for each compared SPH method (hydro_methods.hpp), against the exact solution, which
// is the initial state (sim/analytic/gresho.hpp).
#include "validate/cases/gresho_case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "common/stopwatch.hpp"
#include "sim/analytic/gresho.hpp"
#include "sim/ic/region.hpp"
#include "sim/run/simulation.hpp"
#include "validate/cases/box_runs.hpp"
#include "validate/cases/checks.hpp"
#include "validate/cases/conservation.hpp"
#include "validate/cases/drive.hpp"
#include "validate/cases/measures.hpp"

namespace sphlab::validation {

namespace {

// The vortex fills the box x, y in [-0.5, 0.5]; L1 is taken inside the inscribed circle, where
// the periodic images do not reach (v_phi = 0 beyond 0.4).
constexpr double measured_radius = 0.5;
constexpr double density = 1;

// v_phi of each particle about the z axis, and its distance from it.
struct Polar {
  double radius, v_phi;
};
Polar polar(const Vec3& x, const Vec3& v) {
  const double r = std::hypot(x.x(), x.y());
  return {r, r > 0 ? (x.x() * v.y() - x.y() * v.x()) / r : 0.0};
}

double l1_error(const Particles& gas) {
  double sum = 0, n = 0;
  for (std::size_t i = 0; i < gas.size(); ++i) {
    const Polar p = polar(gas.position[i], gas.velocity[i]);
    if (p.radius >= measured_radius) continue;
    sum += std::abs(p.v_phi - analytic::gresho_velocity(p.radius));
    n += 1;
  }
  return n > 0 ? sum / n : report::not_a_number;
}

}  // namespace

GreshoSettings gresho_settings(Tier tier) {
  GreshoSettings s;
  // The compared three only: with the velocity reconstruction, the conductivity's action in the
  // vortex's balanced pressure gradient is small (validate/README.md, gresho_vortex).
  if (tier == Tier::quick) {
    s.resolutions = {16};
    s.methods = {thesis_hydro_method(), modern_hydro_method()};
  }
  return s;
}

GreshoRun gresho_vortex(Context& context, const GreshoSettings& settings,
                        const HydroMethod& method, int cells, bool record) {
  const Stopwatch clock;
  const ThinBox box = thin_box(method, cells, density, -0.5, -0.5, 0.5, 0.5);
  const PhysicsConfig physics = box_physics(method, settings.gamma, box.domain);
  const double mass = box.mass;
  // Fault::weak_pressure: the gas starts with 20 % too little thermal energy, so the pressure
  // gradient holds 80 % of the centripetal acceleration.
  const double pressure_factor = context.fault() == Fault::weak_pressure ? 0.8 : 1.0;
  ic::RegionSpec region = box_region(box, -0.5, 0.5, density);
  const double energy_per_pressure = pressure_factor / ((settings.gamma - 1) * density);
  region.internal_energy = analytic::gresho_pressure(0) * energy_per_pressure;
  region.velocity = ic::GreshoVortex{Vec3::Zero(), energy_per_pressure};

  Simulation sim(physics, ic::fill_region(region, mass, method.hydro.smoothing.target_neighbours),
                 {});
  sim.initialise(true);
  GreshoRun run;
  const DriveOutcome result =
      advance(sim, settings.end_time, 0.1 * settings.end_time, [&](const Simulation& s) {
        run.t.push_back(s.time());
        run.l1_t.push_back(l1_error(s.gas()));
        return true;
      });
  run.method = method.name;
  run.cells = cells;
  run.spacing = std::cbrt(mass / density);
  run.particles = sim.gas().size();
  run.steps = result.steps;
  run.reached_end = result.stable() && std::abs(sim.time() - settings.end_time) < 1e-12;
  run.l1 = run.reached_end ? l1_error(sim.gas()) : report::not_a_number;
  // v_phi in rings 0.02 wide, out to the measured radius.
  const int rings = 25;
  std::vector<double> sum(rings, 0), r_sum(rings, 0), count(rings, 0);
  for (std::size_t i = 0; i < sim.gas().size(); ++i) {
    const Polar p = polar(sim.gas().position[i], sim.gas().velocity[i]);
    const auto k = static_cast<int>(p.radius / measured_radius * rings);
    if (k >= rings) continue;
    sum[k] += p.v_phi;
    r_sum[k] += p.radius;
    count[k] += 1;
  }
  for (int k = 0; k < rings; ++k)
    if (count[k] > 0) {
      run.radius.push_back(r_sum[k] / count[k]);
      run.v_phi.push_back(sum[k] / count[k]);
    }
  run.seconds = clock.seconds();
  if (record)
    context.record(conservation_record(
        "gresho_vortex", fmt::format("{}_n{}", method.name, cells),
        fmt::format("Gresho vortex, {} lattice cells per unit, {} particles, {}, to t = {:.3g}",
                    cells, run.particles, method.label, sim.time()),
        physics, result));
  return run;
}

namespace {

// L1 at the coarsest resolution, which both tiers run: a guard against a change (no analytic
// bound exists at one resolution), measured when the case or its method last changed.
const std::map<std::string, double> written_l1 = {
    {"thesis", 0.3132}, {"cubic_switch", 0.1631}, {"modern", 0.0566}};

std::string ratios(const std::vector<double>& l1) {
  std::string out;
  for (std::size_t k = 1; k < l1.size(); ++k)
    out += fmt::format("{}{:.2f}", k > 1 ? ", " : "", l1[k] / l1[k - 1]);
  return out;
}

}  // namespace

report::Case gresho_case(Context& context, const GreshoSettings& settings) {
  report::Case c;
  c.name = "gresho_vortex";
  c.description = fmt::format(
      "The Gresho-Chan (1990) vortex: uniform density 1, v_phi = 5r (r < 0.2), 2 - 5r (0.2 <= r "
      "< 0.4), 0 beyond, and the pressure that balances it, P = 5 + 12.5 r^2 inside 0.2, 9 + "
      "12.5 r^2 - 20 r + 4 ln(5r) to 0.4, 3 + 4 ln 2 beyond; gamma = {:.4g}. A stationary flow: "
      "the exact solution at any time is the start. A periodic box 1 x 1 in the vortex's plane "
      "and a few lattice cells deep in z (room for 1.25 support radii either side), filled with "
      "equal-mass particles on a close-packed (fcc) lattice, n cells per unit; global KDK "
      "leapfrog at C = 0.3. L1 = the mean over the particles within R = 0.5 of |v_phi - "
      "v_phi,exact(R)| (v_phi's maximum is 1), at t = {:g} (about one turn at r = 0.2). The "
      "methods: {}.",
      settings.gamma, settings.end_time, method_list(settings.methods));

  report::Chart profile{fmt::format("v_phi(r) at t = {:g}, finest resolution", settings.end_time),
                        "r", "v_phi (ring means)", false, false, {}, ""};
  report::Chart convergence{"L1(v_phi) against particle spacing", "spacing (m / rho)^(1/3)",
                            fmt::format("L1(v_phi) at t = {:g}", settings.end_time), true, true,
                            {}, ""};
  report::Chart history{"L1(v_phi) against time, finest resolution", "t", "L1(v_phi)", false,
                        true, {}, ""};
  std::vector<MethodPoint> speed;
  std::map<std::string, std::vector<GreshoRun>> by_method;
  std::string convergence_caption;
  for (const HydroMethod& method : settings.methods) {
    std::vector<GreshoRun>& runs = by_method[method.name];
    for (const int cells : settings.resolutions)
      runs.push_back(gresho_vortex(context, settings, method, cells, true));
    std::vector<double> spacing, l1;
    std::string listed;
    for (const GreshoRun& r : runs) {
      spacing.push_back(r.spacing);
      l1.push_back(r.l1);
      speed.push_back({method.name, r.seconds, r.l1});
      listed += fmt::format("{}{:.4f} (n = {}, {} particles, {:.1f} s)", listed.empty() ? "" : ", ",
                            r.l1, r.cells, r.particles, r.seconds);
    }
    const GreshoRun& coarsest = runs.front();
    const GreshoRun& finest = runs.back();
    convergence.series.push_back(points(method.name, spacing, l1));
    profile.series.push_back(
        points(fmt::format("{}, n = {}", method.name, finest.cells), finest.radius, finest.v_phi));
    history.series.push_back(line(method.name, finest.t, finest.l1_t));

    const auto guard = written_l1.find(method.name);
    if (guard != written_l1.end() && coarsest.cells == 16)
      c.checks.push_back(make_check(
          {.name = fmt::format("{}_l1_n{}", method.name, coarsest.cells),
           .metric =
               fmt::format("L1(v_phi) at t = {:g}, {} at n = {} ({} particles)", settings.end_time,
                           method.label, coarsest.cells, coarsest.particles),
           .value = coarsest.l1,
           .tolerance = 1.25 * guard->second,
           .reason = fmt::format(
               "a guard, not a physics bound: {:.4f} measured when the case "
               "or its method was last changed (18 Dec 2026), + 25 %; the convergence (full run) "
               "is the physics",
               guard->second),
           .verdict = fmt::format("{}: L1(v_phi) = {}.", method.label, listed),
           .seconds = coarsest.seconds,
           .noise = 0.1}));
    if (runs.size() < 2) continue;
    // Does L1 fall at every step of resolution? The target for the modern combination;
    // for the others, what they do, against the same bound.
    double worst = 0;
    for (std::size_t k = 1; k < l1.size(); ++k)
      worst = std::isfinite(l1[k] / l1[k - 1]) ? std::max(worst, l1[k] / l1[k - 1])
                                                : report::not_a_number;
    const double order = log_log_slope(spacing, l1);
    const bool target = method.name == "modern";
    c.checks.push_back(make_check(
        {.name = fmt::format("{}_l1_falls_every_step", method.name),
         .metric = fmt::format("largest ratio L1(v_phi, finer) / L1(v_phi, coarser) between "
                               "successive resolutions n = {} to {}, {}",
                               coarsest.cells, finest.cells, method.label),
         .value = worst,
         .tolerance = 1.0,
         .reason = target ? "issue 17's target for the modern combination: L1 falls with "
                            "resolution at every step (a ratio below 1)"
                          : "the same bound for comparison: a method whose error grows with "
                            "resolution is broken, not merely inaccurate",
         .verdict = fmt::format("{}: L1(v_phi) {} (ratios {}; order {:.2f} in the spacing).",
                                method.label, listed, ratios(l1), order),
         .seconds = 0,
         .noise = 0.1}));
    c.checks.back().plot_data = {points(fmt::format("{} L1(v_phi)", method.name), spacing, l1)};
    convergence_caption += fmt::format("{}: order {:.2f} (ratios {}). ", method.name, order,
                                       ratios(l1));
  }

  // Where the thesis method fails: at the finest resolution its L1 against the modern one's.
  const auto thesis = by_method.find("thesis");
  const auto modern = by_method.find("modern");
  if (thesis != by_method.end() && modern != by_method.end()) {
    const GreshoRun& t = thesis->second.back();
    const GreshoRun& m = modern->second.back();
    c.checks.push_back(make_check(
        {.name = "thesis_over_modern_l1",
         .metric = fmt::format("L1(v_phi) of the thesis method over the modern combination's at "
                               "n = {}",
                               t.cells),
         .value = t.l1 / m.l1,
         .comparison = report::Comparison::at_least,
         .tolerance = 1.0,
         .reason = "where the thesis method fails: its constant alpha = 1 acts on the shear as "
                   "a physical viscosity nu ~ alpha c h / 10 (Monaghan 2005), which a switch "
                   "removes away from shocks, and its spiky gradient at 57 neighbours keeps a "
                   "larger E0 error than Wendland C4 at 200",
         .verdict = fmt::format("At n = {}: thesis L1 {:.4f} in {:.1f} s, modern {:.4f} in "
                                "{:.1f} s.",
                                t.cells, t.l1, t.seconds, m.l1, m.seconds),
         .seconds = 0,
         .noise = 0.1}));
  }

  std::vector<double> rs, exact;
  for (int k = 0; k <= 250; ++k) {
    rs.push_back(measured_radius * k / 250.0);
    exact.push_back(analytic::gresho_velocity(rs.back()));
  }
  profile.series.push_back(line("exact (Gresho & Chan 1990)", rs, exact));
  profile.caption =
      "Ring means of v_phi at the end: the exact profile is the start, a peak of 1 at r = 0.2; "
      "viscosity acting on the shear lowers and rounds the peak, and the E0 noise of the "
      "pressure gradient scatters the rings about it.";
  convergence.caption = convergence_caption.empty()
                            ? "One resolution per method (--quick): no convergence."
                            : convergence_caption;
  history.caption =
      "L1(v_phi) over the run at the finest resolution: the thesis's constant alpha damps the "
      "shear steadily from the start; a switch leaves alpha at its floor in the vortex.";
  c.charts = {profile, convergence, history,
              speed_accuracy_chart("Speed against accuracy: L1(v_phi) against wall time",
                                   "L1(v_phi) at the end", speed,
                                   "Each method's runs at the resolutions above: further left is "
                                   "cheaper, lower is more accurate.")};
  return c;
}

}  // namespace sphlab::validation
