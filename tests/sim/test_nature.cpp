// Checks against measured nature, which no constant shared between the code and its analytic
// references can fake: every other comparison computes its expected value with the code's own
// G, so a wrong G would pass them all. Here the Earth orbits the Sun, both point masses with the
// code's G, M_sun and M_earth at the code's AU, and the period must be the sidereal year as
// measured (365.256363 d, IAU), to better than a wrong G by a tenth of a percent would allow.
#include <gtest/gtest.h>

#include <cmath>

#include "common/constants.hpp"
#include "sim/run/driver.hpp"
#include "sim/run/simulation.hpp"

namespace sphlab {
namespace {

constexpr double sidereal_year_days = 365.256363004;

// The time the Earth takes to go once round the Sun, from a circular orbit of radius 1 AU,
// integrated with Beeman (thesis eq. 60) at a fixed step of a two-thousandth of a year.
double earth_orbit_period() {
  using namespace constants;
  PhysicsConfig physics;
  physics.hydro.enabled = false;
  physics.integrator = BeemanIntegrator{};
  const double total = M_sun + M_earth;
  const double speed = std::sqrt(G * total / AU);  // relative speed of a circular orbit
  physics.timestep.fixed_dt = year / 2000;
  PointMass sun, earth;
  sun.name = "sun";
  sun.mass = M_sun;
  sun.position = Vec3(-AU * M_earth / total, 0, 0);
  sun.velocity = Vec3(0, -speed * M_earth / total, 0);
  earth.name = "earth";
  earth.mass = M_earth;
  earth.position = Vec3(AU * M_sun / total, 0, 0);
  earth.velocity = Vec3(0, speed * M_sun / total, 0);
  earth.body = 1;
  Simulation sim(physics, Particles{}, {sun, earth});
  sim.initialise();

  // The period is when the Earth's angle about the Sun comes back to zero: y of the relative
  // position turns from negative to positive, interpolated linearly within the step.
  double previous_y = 0, previous_t = 0, period = 0;
  Observer observer;
  observer.on_step = [&](Simulation& s, const StepRecord& step) {
    const Vec3 relative = s.points()[1].position - s.points()[0].position;
    if (previous_y < 0 && relative.y() >= 0) {
      period = previous_t + (step.time - previous_t) * (-previous_y) / (relative.y() - previous_y);
      return Verdict::stop;
    }
    previous_y = relative.y();
    previous_t = step.time;
    return Verdict::go_on;
  };
  drive(sim, {.start = 0, .interval = 0, .end = 1.1 * year, .landing = Schedule::Landing::none},
        {}, observer);
  return period;
}

// The tolerance: the integrator's phase error at 2000 steps per orbit, (2 pi / 2000)^2 / 24 ~ 4e-7,
// the linear interpolation's ~1e-7, and what the two-body model leaves out (the Moon and the
// planets perturb the year by about 1e-6, and the true orbit's semi-major axis is 1.000001 AU):
// 2e-5 of a year. A G wrong by 0.1 % changes the period by 5e-4 of it.
TEST(MeasuredNature, TheEarthGoesRoundTheSunInASiderealYear) {
  const double days = earth_orbit_period() / 86400.0;
  EXPECT_NEAR(days / sidereal_year_days, 1.0, 2e-5) << days << " days";
}

}  // namespace
}  // namespace sphlab
