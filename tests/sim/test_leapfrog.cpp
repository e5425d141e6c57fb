// Kick-drift-kick leapfrog (integrators/leapfrog.hpp): global steps on a Kepler orbit, and the
// block integrator against the global one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "kepler_pair.hpp"
#include "random_sets.hpp"
#include "sim/run/simulation.hpp"

namespace sphlab {
namespace {

constexpr double infinite_cap = std::numeric_limits<double>::infinity();

Simulation leapfrog_kepler(double steps_per_orbit) {
  return testing::kepler_pair(LeapfrogIntegrator{false}, steps_per_orbit);
}

TEST(Leapfrog, KeplerOrbitIsTimeReversible) {
  // KDK is symmetric: stepping forward, reversing the velocities and stepping as many times again
  // retraces the orbit. Only round-off separates the two: 2000 steps of a few ulp each on
  // coordinates of order 1 leave ~1e-13; 1e-11 is that with a margin, while a first-order
  // (irreversible) scheme at this step would miss by ~1e-2.
  Simulation sim = leapfrog_kepler(200);
  const std::vector<Vec3> start = sim.gas().position;
  const std::vector<std::uint32_t> ids = sim.gas().id;
  for (int s = 0; s < 1000; ++s) sim.step(infinite_cap);
  for (auto& v : sim.gas().velocity) v = -v;
  for (int s = 0; s < 1000; ++s) sim.step(infinite_cap);
  for (std::size_t i = 0; i < 2; ++i) {
    const std::size_t k = sim.gas().id[i] == ids[0] ? 0 : 1;
    EXPECT_LT((sim.gas().position[i] - start[k]).norm(), 1e-11);
  }
}

TEST(Leapfrog, KeplerEnergyErrorDoesNotDriftOver1000Orbits) {
  // Symplectic: the energy error oscillates through each pericentre passage (O(dt^2), a few 1e-3
  // at 200 steps per orbit, e = 0.5) but does not grow. The worst error over the last ten of 1000
  // orbits must stay within 5% of that over the first ten; a method with a secular drift of the
  // first-orbit size per orbit would be ~100 times over.
  Simulation sim = leapfrog_kepler(200);
  const double e0 = sim.diagnostics().total_energy();
  double first = 0, last = 0;
  for (int orbit = 0; orbit < 1000; ++orbit)
    for (int s = 0; s < 200; ++s) {
      sim.step(infinite_cap);
      const double error = std::abs(sim.diagnostics().total_energy() / e0 - 1);
      if (orbit < 10) first = std::max(first, error);
      if (orbit >= 990) last = std::max(last, error);
    }
  EXPECT_GT(first, 1e-6);  // the oscillation is there to compare with
  EXPECT_LT(first, 1e-2);
  EXPECT_LT(last, 1.05 * first) << "first ten orbits " << first << ", last ten " << last;
}

// Gas with self-gravity and hydro: a random clump in motion.
PhysicsConfig gas_physics(bool block) {
  PhysicsConfig physics;
  physics.gravity.G = 1.0;
  physics.gravity.softening = 0.02;
  physics.gravity.method = gravity::DirectSettings{};
  physics.eos = eos::IdealGas{5.0 / 3.0};
  physics.integrator = LeapfrogIntegrator{block};
  return physics;
}

Particles moving_cloud() {
  Particles gas = testing::random_cloud(400, 5, true);
  std::mt19937_64 random(9);
  std::normal_distribution<double> gaussian(0, 0.3);
  for (auto& v : gas.velocity) v = Vec3(gaussian(random), gaussian(random), gaussian(random));
  return gas;
}

TEST(Leapfrog, BlockStepsInOneBinEqualGlobalLeapfrog) {
  // With max_dt below every particle's own step, every particle sits in bin 0 and each cycle is
  // one global KDK step of max_dt: the two runs must agree to round-off (the block run's time
  // is counted in ticks of cycle / 2^40, exact powers of two, and the limiter has nothing to do).
  // 1e-12 of the cloud's size over 20 steps; a different scheme differs at O(dt^2) ~ 1e-6.
  Simulation global(gas_physics(false), moving_cloud(), {});
  Simulation block(gas_physics(true), moving_cloud(), {});
  global.initialise();
  block.initialise();
  const double dt = 0.25 * global.smallest_step();
  for (int s = 0; s < 20; ++s) {
    ASSERT_LT(dt, 0.5 * block.smallest_step()) << "a particle would leave bin 0";
    global.step(dt);
    block.step(dt);
    ASSERT_TRUE(block.synchronised());
    EXPECT_EQ(block.occupied_bins(), 1);
  }
  EXPECT_DOUBLE_EQ(global.time(), block.time());
  const Particles& a = global.gas();
  const Particles& b = block.gas();
  ASSERT_EQ(a.size(), b.size());
  std::vector<std::size_t> by_id(a.size());
  for (std::size_t i = 0; i < b.size(); ++i) by_id[b.id[i]] = i;
  double worst_position = 0, worst_velocity = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::size_t j = by_id[a.id[i]];
    worst_position = std::max(worst_position, (a.position[i] - b.position[j]).norm());
    worst_velocity = std::max(worst_velocity, (a.velocity[i] - b.velocity[j]).norm());
  }
  EXPECT_LT(worst_position, 1e-12);
  EXPECT_LT(worst_velocity, 1e-11);  // speeds ~0.5 and accelerations ~10: a few ulp of those
}

}  // namespace
}  // namespace sphlab
