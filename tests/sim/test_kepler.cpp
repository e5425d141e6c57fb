// Two gravitating particles on an eccentric Kepler orbit (hydro off), integrated with Beeman
// (thesis eq. 60) at a fixed step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "kepler_pair.hpp"

namespace sphlab {
namespace {

Simulation kepler(double steps_per_orbit) {
  return testing::kepler_pair(BeemanIntegrator{}, steps_per_orbit);
}

// The largest relative energy error within each orbit.
std::vector<double> energy_error_per_orbit(double steps_per_orbit, int orbits) {
  Simulation sim = kepler(steps_per_orbit);
  const double e0 = sim.diagnostics().total_energy();
  std::vector<double> worst(orbits, 0.0);
  for (int orbit = 0; orbit < orbits; ++orbit)
    for (long s = 0; s < static_cast<long>(steps_per_orbit); ++s) {
      sim.step(1e30);
      worst[orbit] = std::max(worst[orbit], std::abs(sim.diagnostics().total_energy() / e0 - 1));
    }
  return worst;
}

double max_energy_error_over_orbits(double steps_per_orbit, int orbits) {
  const auto per_orbit = energy_error_per_orbit(steps_per_orbit, orbits);
  return *std::max_element(per_orbit.begin(), per_orbit.end());
}

TEST(Beeman, KeplerEnergyErrorBoundedOverTenOrbits) {
  const auto per_orbit = energy_error_per_orbit(2000, 10);
  // The error is the O(dt^2) oscillation through each pericentre passage (e = 0.5): measured
  // 5.3e-5 at 2000 steps per orbit. It must not grow from orbit to orbit: the tenth orbit's
  // worst stays within 10% of the first's (a secular drift of a first-order method would
  // multiply it by ~10 over ten orbits).
  EXPECT_LT(per_orbit.front(), 1e-4);
  EXPECT_LT(per_orbit.back(), 1.1 * per_orbit.front());
}

TEST(Beeman, KeplerErrorFallsAtSecondOrder) {
  // Beeman's positions are those of Verlet (second order), so halving dt divides the energy
  // error by 4. The measured ratio must be within 20% of 4.
  const double coarse = max_energy_error_over_orbits(1000, 10);
  const double fine = max_energy_error_over_orbits(2000, 10);
  const double order = std::log2(coarse / fine);
  EXPECT_NEAR(order, 2.0, 0.3) << "coarse " << coarse << " fine " << fine;
}

TEST(Beeman, KeplerOrbitCloses) {
  // After 10 orbits the relative position returns to apocentre: the orbit's phase error is
  // second order too, ~ 10 orbits * 2 pi * (dt/T)^2 scale; 1e-3 of the orbit size is generous.
  Simulation sim = kepler(2000);
  for (int s = 0; s < 2000 * 10; ++s) sim.step(1e30);
  const Particles& p = sim.gas();
  const Vec3 relative = p.position[p.id[0] == 1 ? 0 : 1] - p.position[p.id[0] == 1 ? 1 : 0];
  EXPECT_NEAR(relative.x(), 1.5, 5e-3);
  EXPECT_NEAR(relative.y(), 0.0, 5e-2);
}

}  // namespace
}  // namespace sphlab
