// Gas absorbed by a point mass: mass, momentum and angular momentum conserved to round-off, and
// the energy that leaves is accounted for.
#include <gtest/gtest.h>

#include <limits>

#include "random_sets.hpp"
#include "sim/run/simulation.hpp"
#include "sim/sinks/accretion.hpp"

namespace sphlab {
namespace {

TEST(Accretion, ConservesMassMomentumAndAngularMomentum) {
  PhysicsConfig physics;
  physics.hydro.enabled = false;
  physics.gravity.G = 1.0;
  physics.gravity.softening = 0.01;
  physics.gravity.method = gravity::DirectSettings{};
  Particles gas = testing::random_cloud(500, 11);
  std::mt19937_64 random(3);
  std::normal_distribution<double> gaussian(0, 0.2);
  for (auto& v : gas.velocity) v = Vec3(gaussian(random), gaussian(random), gaussian(random));
  PointMass planet;
  planet.position = Vec3(0.5, 0.5, 0.5);
  planet.velocity = Vec3(0.1, 0, 0);
  planet.mass = 2.0;
  planet.accretion_radius = 0.2;
  Simulation sim(physics, gas, {planet});
  sim.initialise();
  const Diagnostics before = sim.diagnostics();
  double mass_before = planet.mass;
  for (double m : sim.gas().mass) mass_before += m;

  for (int step = 0; step < 5; ++step) sim.step(1e-3);
  const Diagnostics after = sim.diagnostics();
  double mass_after = sim.points()[0].mass;
  for (double m : sim.gas().mass) mass_after += m;

  EXPECT_GT(sim.accreted_particles(), 10u);  // the sphere of radius 0.2 held ~ 3% of them
  EXPECT_NEAR(mass_after, mass_before, 1e-14 * mass_before);  // round-off
  const double p_scale = 2.0 * 0.1 + 1.0 * 0.3;
  EXPECT_LT((after.momentum - before.momentum).norm() / p_scale, 1e-13);
  // Angular momentum: the accreted orbital part becomes spin exactly; five steps of Beeman at
  // dt = 1e-3 add their own O(dt^2) change, ~1e-7 of the total here.
  EXPECT_LT((after.angular_momentum - before.angular_momentum).norm() / before.angular_momentum.norm(),
            1e-5);
  // Energy: what stayed plus what left equals what was there, to the integrator's error.
  const double scale = before.kinetic_energy + std::abs(before.potential_energy);
  EXPECT_LT(std::abs(after.conserved_energy() - before.conserved_energy()) / scale, 1e-5);
  // The absorbed gas was bound to the planet: its (negative) binding energy left with it.
  EXPECT_LT(after.accreted_energy, 0);
}

TEST(Accretion, MergesExactlyAtTheCentreOfMass) {
  Particles gas;
  gas.resize(1);
  gas.position[0] = Vec3(1, 0, 0);
  gas.velocity[0] = Vec3(0, 2, 0);
  gas.mass[0] = 1;
  PointMass point;
  point.mass = 3;
  point.accretion_radius = 2;
  std::vector<PointMass> points{point};
  std::vector<char> absorbed(gas.size(), 0);
  const sinks::AccretionResult result = sinks::accrete(gas, points, 0.1, 1.0, nullptr, true, absorbed);
  EXPECT_EQ(result.absorbed, 1u);
  EXPECT_EQ(absorbed[0], 1);
  EXPECT_DOUBLE_EQ(points[0].mass, 4);
  EXPECT_NEAR((points[0].position - Vec3(0.25, 0, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((points[0].velocity - Vec3(0, 0.5, 0)).norm(), 0, 1e-15);
  // Spin = total L - L of the merged body = (1,0,0) x (0,2,0) - 4 (0.25,0,0) x (0,0.5,0).
  EXPECT_NEAR((points[0].spin - Vec3(0, 0, 1.5)).norm(), 0, 1e-15);
}


// A sink (Bate, Bonnell & Price 1995) inside whose accretion radius sit two gas particles: one
// slow (bound), one faster than the escape speed (unbound).
TEST(Sink, AccretesBoundGasExactlyAndRefusesUnboundGas) {
  const double G = 1.0, eps = 0.01;
  PointMass sink;
  sink.mass = 2;
  sink.position = Vec3(0.3, -0.2, 0.1);
  sink.velocity = Vec3(0.05, 0.02, -0.01);
  sink.accretion_radius = 0.5;
  sink.sink = true;
  Particles gas;
  gas.resize(2);
  const Vec3 offset(0.2, 0.1, 0);  // r = 0.22: escape speed sqrt(2 G M / r) ~ 4.2
  for (std::size_t i = 0; i < 2; ++i) {
    gas.position[i] = sink.position + (i == 0 ? offset : -offset);
    gas.mass[i] = 0.01 * static_cast<double>(i + 1);
    gas.id[i] = static_cast<std::uint32_t>(i);
  }
  gas.velocity[0] = sink.velocity + Vec3(0, 0.1, 0.05);  // bound, |r x v| far below sqrt(G M r_acc)
  gas.velocity[1] = sink.velocity + Vec3(0, 0, 6.0);    // above the escape speed
  std::vector<PointMass> points{sink};
  const double mass_before = sink.mass + gas.mass[0] + gas.mass[1];
  const Vec3 momentum_before = sink.mass * sink.velocity + gas.mass[0] * gas.velocity[0] +
                               gas.mass[1] * gas.velocity[1];
  std::vector<char> absorbed(gas.size(), 0);
  const sinks::AccretionResult result = sinks::accrete(gas, points, eps, G, nullptr, true, absorbed);
  EXPECT_EQ(result.absorbed, 1u);
  EXPECT_EQ(absorbed[0], 1);  // bound: swallowed
  EXPECT_EQ(absorbed[1], 0);  // unbound although inside the accretion radius: refused
  const double mass_after = points[0].mass + gas.mass[1];
  const Vec3 momentum_after = points[0].mass * points[0].velocity + gas.mass[1] * gas.velocity[1];
  // Exact up to the rounding of one sum and one division: a few ulp of the totals.
  EXPECT_NEAR(mass_after, mass_before, 4 * std::numeric_limits<double>::epsilon() * mass_before);
  EXPECT_LT((momentum_after - momentum_before).norm(),
            8 * std::numeric_limits<double>::epsilon() * momentum_before.norm() + 1e-17);
}

}  // namespace
}  // namespace sphlab
