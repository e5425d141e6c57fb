// Roche break-up: a fluid moon on a circular orbit about a point planet is torn apart inside the
// Roche limit and survives outside it; a bisection measures the critical distance.
#include <fmt/format.h>

#include <cmath>

#include "sim/analytic/roche.hpp"
#include "sim/analytic/timescales.hpp"
#include "sim/ic/sphere.hpp"
#include "validate/cases/cases.hpp"
#include "validate/cases/checks.hpp"
#include "validate/cases/conservation.hpp"
#include "validate/cases/measures.hpp"
#include "validate/cases/stars.hpp"

namespace sphlab::validation {

namespace {

// The Earth-Moon mass ratio of scenes/roche.toml, in the moon's units (M_m = R_m = G = 1).
constexpr double planet_mass = 81.3;
// The planet's Plummer softening: a point planet well inside the innermost orbit (0.6 d_Roche
// = 6.3 R_m), where its pull is 1 % short of Newton's only within 4 R_m of it.
constexpr double planet_softening = 0.5;
// The planet absorbs gas that reaches its surface, as in scenes/roche.toml: Earth's radius in the
// Moon's (6371 km / 1737.4 km). Without it, debris falling past a point planet heats without
// bound and takes steps a hundred times shorter than the moon's.
constexpr double planet_radius = 3.67;
// The largest smoothing length, as scenes/roche.toml's h_max = 2000 km: a lone debris particle
// stays lone (thesis §7.1) instead of growing h to reach the moon across the orbit, where
// eq. (49)'s adaptive h without correction terms no longer conserves energy.
constexpr double max_smoothing_length = 1.15;
// The moon's self-bound mass is counted from the particles within this radius of its deepest
// potential point (measures.hpp), about a third of its mass for the relaxed n = 1 star.
constexpr double bound_seed_radius = 0.5;

constexpr auto applicable_limit = analytic::RocheSatellite::fluid;

double fluid_roche_distance() {
  return analytic::roche_limit_from_masses(applicable_limit, 1.0, planet_mass, 1.0);
}

}  // namespace

RocheSettings roche_settings(Tier tier) {
  RocheSettings s;
  if (tier == Tier::quick) {
    s.particles = 500;
    s.orbits = 1.5;
    s.bisection_steps = 2;
  } else {
    s.particles = 2000;
    s.orbits = 2;
    s.bisection_steps = 4;
  }
  return s;
}

RocheOutcome roche_orbit(Context& context, const RocheSettings& settings, double distance,
                         bool record) {
  const Stopwatch clock;
  const RelaxedStar& star = context.relaxed_star({1.0, settings.particles, {}});
  PhysicsConfig physics = run_physics(star.physics, context.fault());
  // Thesis eq. (59) limits a step by h / |v|, which for a moon moving at its orbital speed
  // (2.8 times its internal sound speed at d_Roche) follows the bulk motion, not the flow: the
  // tidal field's time scale is the orbit, which the force limit (58) resolves.
  physics.timestep.velocity_limiter = false;
  physics.hydro.smoothing.h_max = max_smoothing_length;

  const double d = distance * fluid_roche_distance();
  const double speed = analytic::circular_orbit_speed(d, planet_mass + 1.0, unit_G);
  const double period = analytic::circular_orbit_period(d, planet_mass + 1.0, unit_G);
  const double omega = speed / d;
  // Both bodies about the common centre of mass, the moon synchronously rotating (a fluid moon
  // that has long been tidally locked, the state the Roche limit describes), rotating with the
  // orbit, so its tidal bulge starts in equilibrium orientation.
  Particles moon = star.particles;
  const double moon_share = planet_mass / (planet_mass + 1.0);
  const Vec3 moon_centre(moon_share * d, 0, 0);
  const Vec3 moon_velocity(0, moon_share * speed, 0);
  for (std::size_t i = 0; i < moon.size(); ++i) {
    const Vec3 offset = moon.position[i];
    moon.position[i] = moon_centre + offset;
    moon.velocity[i] = moon_velocity + Vec3(-omega * offset.y(), omega * offset.x(), 0);
  }
  PointMass planet;
  planet.name = "planet";
  planet.mass = (context.fault() == Fault::heavy_planet ? 3.0 : 1.0) * planet_mass;
  planet.position = Vec3(-(1 - moon_share) * d, 0, 0);
  planet.velocity = Vec3(0, -(1 - moon_share) * speed, 0);
  planet.softening = planet_softening;
  planet.radius = planet_radius;
  planet.accretion_radius = planet_radius;
  planet.body = 1;

  Simulation sim(physics, std::move(moon), {planet});
  sim.initialise();
  RocheOutcome out;
  out.distance = distance;
  const double softening = physics.gravity.softening;
  const DriveOutcome result =
      advance(sim, settings.orbits * period, 0.25 * period, [&](const Simulation& s) {
        out.t.push_back(s.time() / period);
        out.bound.push_back(bound_mass_fraction(s.gas(), physics.gravity.G, softening,
                                                bound_seed_radius));
        return true;
      });
  out.bound_fraction = out.bound.back();
  out.disrupted = out.bound_fraction < settings.bound_threshold;
  out.seconds = clock.seconds();
  if (record)
    context.record(conservation_record(
        "roche_breakup", fmt::format("d{:g}", distance),
        fmt::format("moon at {:g} d_Roche, N = {}, {:g} orbits", distance, settings.particles,
                    settings.orbits),
        physics, result));
  return out;
}

RocheBisection roche_bisection(Context& context, const RocheSettings& settings, double inside,
                               double outside) {
  const Stopwatch clock;
  RocheBisection b{inside, outside};
  for (int step = 0; step < settings.bisection_steps; ++step) {
    const double mid = 0.5 * (b.inside + b.outside);
    (roche_orbit(context, settings, mid, false).disrupted ? b.inside : b.outside) = mid;
  }
  b.seconds = clock.seconds();
  return b;
}

report::Case roche_case(Context& context, const RocheSettings& settings) {
  report::Case c;
  c.name = "roche_breakup";
  const double d_roche = fluid_roche_distance();
  c.description = fmt::format(
      "A fluid moon (the relaxed n = 1 polytrope of polytrope_equilibrium, M_m = R_m = G = 1, "
      "N = {}) in synchronous rotation on a circular orbit about a point planet of the "
      "Earth-Moon mass ratio {:g} (softening {:g} R_m; both bodies move). The applicable "
      "analytic limit is Roche's fluid one, d = 2.44 R_p (rho_p / rho_m)^(1/3) = 2.44 R_m "
      "(M_p / M_m)^(1/3) = {:.3f} R_m (thesis §9.3, scenes/roche.toml; 2.455 for an "
      "incompressible synchronous moon, 1.26 for a rigid one, which holds only for a solid "
      "body). Disrupted: less than {:g} of the mass still self-bound (energy relative to the "
      "bound set negative, iterated) after {:g} orbital periods at the distance. Then a "
      "bisection between the innermost surviving and outermost disrupted distance.",
      settings.particles, planet_mass, planet_softening, d_roche, settings.bound_threshold,
      settings.orbits);
  report::Chart fates{"Bound mass of the moon over its orbits", "t / orbital period",
                      "self-bound mass fraction", false, false, {},
                      "Moons inside the Roche limit lose their self-bound mass within about an "
                      "orbit; outside it they keep nearly all of it."};
  double inside = 0, outside = 1e30;
  for (const double distance : settings.distances) {
    const RocheOutcome o = roche_orbit(context, settings, distance, true);
    const bool expect_disrupted = distance < 1;
    fates.series.push_back(line(fmt::format("d = {:g} d_Roche", distance), o.t, o.bound));
    report::Check check = make_check(
        {.name = fmt::format("d{:g}_{}", distance, expect_disrupted ? "disrupted" : "survives"),
         .metric = fmt::format("self-bound mass fraction after {:g} orbits at d = {:g} d_Roche",
                               settings.orbits, distance),
         .value = o.bound_fraction,
         .comparison =
             expect_disrupted ? report::Comparison::at_most : report::Comparison::at_least,
         .tolerance = settings.bound_threshold,
         .reason =
             expect_disrupted
                 ? "inside the limit tides exceed self-gravity: most of the mass must be unbound"
                 : "outside the limit the moon survives: most of the mass must stay bound",
         .verdict = fmt::format("{} ({:.0f} % bound).", o.disrupted ? "disrupted" : "survived",
                                100 * o.bound_fraction),
         .seconds = o.seconds,
         .noise = 0.2});
    check.plot_data = {line("bound", o.t, o.bound)};
    c.checks.push_back(std::move(check));
    if (o.disrupted) inside = std::max(inside, distance);
    if (!o.disrupted) outside = std::min(outside, distance);
  }

  if (inside > 0 && outside < 1e30 && inside < outside) {
    const RocheBisection b = roche_bisection(context, settings, inside, outside);
    const double half_width = 0.5 * (b.outside - b.inside);
    const double critical = b.critical();
    // The applicable limits: Roche's 2.44 is for a homogeneous fluid moon; a centrally
    // condensed one breaks up when its surface reaches the Roche lobe (roche.hpp), at
    // Eggleton's lobe-filling distance. An n = 1 polytrope lies between the two, so the check
    // holds the measurement within that band, widened by the bisection's final half-width.
    const double lobe = analytic::roche_lobe_filling_distance(1.0, planet_mass, 1.0) / d_roche;
    const double expected = 0.5 * (lobe + 1.0);
    const double tolerance = 0.5 * (1.0 - lobe) + half_width;
    c.checks.push_back(make_check(
        {.name = "critical_distance",
         .metric =
             fmt::format("critical distance / d_Roche(fluid) by {} bisection steps (middle of the "
                         "final bracket [{:.4g}, {:.4g}])",
                         settings.bisection_steps, b.inside, b.outside),
         .value = critical,
         .comparison = report::Comparison::within,
         .tolerance = tolerance,
         .expected = expected,
         .reason = fmt::format(
             "between the Roche-lobe-filling distance of a condensed moon (Eggleton "
             "1983: {:.3f} d_Roche) and the homogeneous fluid limit (1), widened by the "
             "bracket's half-width {:.3g}",
             lobe, half_width),
         .verdict =
             fmt::format("The moon breaks up inside {:.3g} d_Roche = {:.3f} R_m (M_p/M_m)^(1/3): "
                         "{:+.1f} % from the fluid limit 2.44 (the goal is 5 %), {:+.1f} % "
                         "from the Roche-lobe-filling distance {:.3f}.",
                         critical, critical * 2.44, 100 * (critical - 1),
                         100 * (critical / lobe - 1), lobe * 2.44),
         .seconds = b.seconds,
         .noise = 0.1}));
  } else {
    c.checks.push_back(report::not_run(
        "critical_distance", "critical distance / d_Roche(fluid) by bisection",
        "the four distances did not bracket the limit, so there was nothing to bisect"));
  }
  c.charts = {fates};
  return c;
}

}  // namespace sphlab::validation
