// The one stepping driver (sim/run/driver.hpp): landing on output times, the observer, and the
// health checks that stop an unstable run with a diagnosis.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "kepler_pair.hpp"
#include "sim/ic/distributions.hpp"
#include "sim/run/driver.hpp"

namespace sphlab {
namespace {

constexpr double infinite = std::numeric_limits<double>::infinity();
const HealthLimits no_energy_bound{.max_energy_error = infinite};

// The Kepler pair's period (kepler_pair.hpp: unit masses, a = 1, G = 1).
const double period = 2 * testing::pi * std::sqrt(1.0 / 2.0);

// Output times are sums of shortened steps: equal to start + k * interval to round-off
// (a few ulps of the time per step, some tens of steps per output).
constexpr double landing_round_off = 1e-12;

TEST(Driver, LandsOnEveryOutputTimeAndStopsAtTheLastBeforeTheEnd) {
  Simulation sim = testing::kepler_pair(BeemanIntegrator{}, 37);  // no output is a step boundary
  std::vector<double> times;
  Observer observer;
  observer.on_output = [&](Simulation& s, int k, const Diagnostics& d) {
    EXPECT_EQ(static_cast<std::size_t>(k), times.size());
    EXPECT_EQ(d.time, s.time());
    times.push_back(s.time());
    return Verdict::go_on;
  };
  const Schedule schedule{.start = 0, .interval = period / 10, .end = 1.05 * period};
  const DriveOutcome outcome = drive(sim, schedule, no_energy_bound, observer);
  EXPECT_EQ(outcome.status, DriveOutcome::Status::finished);
  ASSERT_EQ(times.size(), 11u);  // 0, T/10, ..., T: 1.05 T is not an output time
  EXPECT_EQ(outcome.outputs, 11);
  for (std::size_t k = 0; k < times.size(); ++k)
    EXPECT_NEAR(times[k], schedule.output_time(static_cast<int>(k)), landing_round_off * period);
  EXPECT_EQ(outcome.last.time, sim.time());
}

TEST(Driver, LandsOnTheEndTooWhenAsked) {
  Simulation sim = testing::kepler_pair(BeemanIntegrator{}, 37);
  const DriveOutcome outcome = drive(sim,
                                     {.start = 0,
                                      .interval = period / 10,
                                      .end = 1.05 * period,
                                      .landing = Schedule::Landing::outputs_and_end},
                                     no_energy_bound, {});
  EXPECT_EQ(outcome.outputs, 12);
  EXPECT_NEAR(sim.time(), 1.05 * period, landing_round_off * period);
}

TEST(Driver, UnlandedRunTakesTheSimulationsOwnStepsUntilTheEnd) {
  Simulation sim = testing::kepler_pair(BeemanIntegrator{}, 37);
  const double dt = sim.config().timestep.fixed_dt;
  std::vector<double> steps;
  Observer observer;
  observer.on_step = [&](Simulation&, const StepRecord& step) {
    steps.push_back(step.dt);
    return Verdict::go_on;
  };
  drive(sim, {.end = 10.5 * dt, .landing = Schedule::Landing::none}, no_energy_bound, observer);
  ASSERT_EQ(steps.size(), 11u);  // the first step to reach the end is the last
  for (const double step : steps) EXPECT_EQ(step, dt);  // never shortened
}

TEST(Driver, ObserverCanStopTheRun) {
  Simulation sim = testing::kepler_pair(BeemanIntegrator{}, 100);
  Observer observer;
  observer.on_step = [](Simulation&, const StepRecord& step) {
    return step.step < 7 ? Verdict::go_on : Verdict::stop;
  };
  const DriveOutcome outcome =
      drive(sim, {.interval = period, .end = 10 * period}, no_energy_bound, observer);
  EXPECT_EQ(outcome.status, DriveOutcome::Status::stopped_by_observer);
  EXPECT_EQ(outcome.steps, 7);
  EXPECT_TRUE(outcome.stable());
}

TEST(Driver, StopsWhenTheStateGoesNonFinite) {
  Simulation sim = testing::kepler_pair(BeemanIntegrator{}, 100);
  Observer observer;
  observer.on_step = [](Simulation& s, const StepRecord& step) {
    if (step.step == 5) s.gas().velocity[0].x() = std::numeric_limits<double>::quiet_NaN();
    return Verdict::go_on;
  };
  const DriveOutcome outcome =
      drive(sim, {.interval = period, .end = 10 * period}, no_energy_bound, observer);
  EXPECT_EQ(outcome.status, DriveOutcome::Status::unstable);
  EXPECT_NE(outcome.diagnosis.find("no longer finite"), std::string::npos) << outcome.diagnosis;
  EXPECT_EQ(outcome.steps, 6);  // the step after the damage carries it into the energies
  EXPECT_TRUE(outcome.last.finite());  // the last good output is kept
}

TEST(Driver, StopsWhenTheTimeStepCollapses) {
  // A cold uniform ball under its own gravity falls in within one free-fall time; the force
  // and velocity limiters (eq. 58, 59) shorten the global step as it does, by far more than
  // the factor 4 allowed here before the end time of 2 t_ff.
  PhysicsConfig physics;
  physics.hydro.enabled = false;
  physics.gravity.G = 1;
  physics.gravity.softening = 0.01;
  physics.gravity.method = gravity::DirectSettings{};
  Simulation sim(physics, ic::uniform_ball(400, 3), {});
  sim.initialise();
  const double free_fall = std::sqrt(3 * testing::pi / 32 / (3 / (4 * testing::pi)));
  const DriveOutcome outcome = drive(sim, {.interval = free_fall / 10, .end = 2 * free_fall},
                                     {.max_energy_error = infinite, .dt_collapse_factor = 0.25},
                                     {});
  EXPECT_EQ(outcome.status, DriveOutcome::Status::unstable);
  EXPECT_NE(outcome.diagnosis.find("time step collapsed"), std::string::npos) << outcome.diagnosis;
  EXPECT_LT(sim.time(), 1.2 * free_fall);
}

TEST(Driver, StopsWhenTheEnergyJumps) {
  // Twenty fixed Beeman steps per orbit of an e = 0.5 Kepler pair: the energy error through
  // pericentre is of order (dt / t_peri)^2 ~ 1e-2, far beyond a bound of 1e-6.
  Simulation sim = testing::kepler_pair(BeemanIntegrator{}, 20);
  const DriveOutcome outcome = drive(sim, {.interval = period / 4, .end = 3 * period},
                                     {.max_energy_error = 1e-6}, {});
  EXPECT_EQ(outcome.status, DriveOutcome::Status::unstable);
  EXPECT_NE(outcome.diagnosis.find("total energy jumped"), std::string::npos) << outcome.diagnosis;
  EXPECT_LT(sim.time(), period);
  EXPECT_LE(conservation_errors(outcome.first, outcome.last).energy, 1e-6);
}

TEST(ConservationErrors, MomentumAndAngularMomentumScalesBoundWhatTheEnergyAllows) {
  // |p| <= sqrt(2 M E_kin) and |L| <= sqrt(2 E_kin sum m x^2) (Cauchy-Schwarz): measured from a
  // state with p = L = 0, the errors of any state with the same energies are at most 1.
  Particles p = ic::uniform_ball(200, 5);
  for (std::size_t i = 0; i < p.size(); ++i)
    p.velocity[i] = Vec3(1.0 + 0.3 * p.position[i].y(), -0.5 * p.position[i].x(), 0.2);
  Diagnostics now;
  for (std::size_t i = 0; i < p.size(); ++i) {
    now.kinetic_energy += 0.5 * p.mass[i] * p.velocity[i].squaredNorm();
    now.momentum += p.mass[i] * p.velocity[i];
    now.angular_momentum += p.mass[i] * p.position[i].cross(p.velocity[i]);
    now.mass += p.mass[i];
    now.mass_moment += p.mass[i] * p.position[i].squaredNorm();
  }
  Diagnostics start = now;
  start.momentum = start.angular_momentum = Vec3::Zero();
  const ConservationErrors e = conservation_errors(start, now);
  EXPECT_EQ(e.energy, 0);
  EXPECT_GT(e.momentum, 0.5);  // the flow is mostly uniform: close to the bound
  EXPECT_LE(e.momentum, 1);
  EXPECT_GT(e.angular_momentum, 0);
  EXPECT_LE(e.angular_momentum, 1);
}

}  // namespace
}  // namespace sphlab
