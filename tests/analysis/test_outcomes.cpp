// The outcome measures on synthetic states whose answers are known by construction: a clump in
// virial equilibrium with particles flung out of it far faster than its escape speed, a cloud
// hot enough to fly apart, sinks and the densest particle.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sim/analysis/outcomes.hpp"

namespace sphlab::analysis {
namespace {

constexpr double G = 6.67430e-11;

// A uniform sphere of `n` particles (mass M, radius R) about `centre`, moving with `bulk`, each
// with a random velocity of rms `sigma` about it.
void add_sphere(State& s, std::size_t n, double M, double R, const Vec3& centre, const Vec3& bulk,
                double sigma, std::uint16_t body, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> g(0, sigma / std::sqrt(3.0));
  for (std::size_t k = 0; k < n;) {
    const Vec3 x(u(rng), u(rng), u(rng));
    if (x.squaredNorm() > 1) continue;
    s.position.push_back(centre + R * x);
    s.velocity.push_back(bulk + Vec3(g(rng), g(rng), g(rng)));
    s.mass.push_back(M / n);
    s.density.push_back(M / (4.0 / 3.0 * M_PI * R * R * R));
    s.body.push_back(body);
    ++k;
  }
}

TEST(Outcomes, BoundMassKeepsTheClumpAndDropsTheFastParticles) {
  std::mt19937_64 rng(7);
  State s;
  s.G = G;
  const double M = 7e22, R = 1.7e6;
  // Virial speed sqrt(G M / R) ~ 1.7 km/s; a tenth of it keeps every particle deeply bound
  // (a uniform sphere's potential is at most -G M / R at the surface).
  const double v_virial = std::sqrt(G * M / R);
  const Vec3 orbit(0, 1000, 0);  // a bulk motion that the centre-of-mass frame must remove
  add_sphere(s, 800, M, R, Vec3(1e7, 0, 0), orbit, 0.1 * v_virial, 0, rng);
  // 200 particles of the same body flung out at ten times the escape speed from the centre
  // (sqrt(3 G M / R) for a uniform sphere): unbound whatever the exact potential.
  const double flung = 10 * std::sqrt(3 * G * M / R);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 200; ++k) {
    Vec3 direction(u(rng), u(rng), u(rng));
    direction.normalize();
    s.position.push_back(Vec3(1e7, 0, 0) + 3 * R * direction);
    s.velocity.push_back(orbit + flung * direction);
    s.mass.push_back(M / 800);
    s.density.push_back(1);
    s.body.push_back(0);
  }
  s.softening = 0.05 * R;
  const BoundMass bound = bound_mass(s, 0);
  // Every clump particle stays, every flung one leaves: the answer is exact by construction.
  EXPECT_EQ(bound.particles, 800u);
  EXPECT_NEAR(bound.mass, M, 1e-9 * M);
  EXPECT_NEAR((bound.centre_velocity - orbit).norm(), 0, 0.05 * v_virial);
  EXPECT_GE(bound.iterations, 2);  // the flung particles left on the first pass

  // Only the flung particles escape the system (their mass: 200 of the 1000).
  EXPECT_NEAR(escaping_mass(s), 200 * M / 800, 1e-9 * M);
}

// A cold Earth-like planet (body 0) and a moon-sized clump (body 1), each a uniform sphere: the
// clump's orbit decides whether it is counted as orbiting beyond the Roche limit.
class OrbitingMassOf : public ::testing::Test {
 protected:
  static constexpr double M = 6e24, R = 6.4e6, m = 7e22, r = 1.7e6;
  // The state with the clump's centre at `distance` from the planet's, moving at `speed`
  // (perpendicular to the line between them).
  State with_clump(double distance, double speed) const {
    std::mt19937_64 rng(3);
    State s;
    s.G = G;
    s.softening = 0.05 * r;
    add_sphere(s, 2000, M, R, Vec3::Zero(), Vec3::Zero(), 0.01 * std::sqrt(G * M / R), 0, rng);
    add_sphere(s, 200, m, r, Vec3(distance, 0, 0), Vec3(0, speed, 0), 0, 1, rng);
    return s;
  }
  double circular(double distance) const { return std::sqrt(G * M / distance); }
};

TEST_F(OrbitingMassOf, AClumpOnACircularOrbitBeyondTheRocheLimit) {
  // 7 planet radii, the distance of the default giant impact's clump at 1e4 s.
  const OrbitingMass o = orbiting_mass(with_clump(7 * R, circular(7 * R)), 0);
  // The 95 % radius of a uniform sphere is 0.95^(1/3) R = 0.983 R, to the sampling's scatter
  // of the outermost particles (2000 of them: about a percent).
  EXPECT_NEAR(o.planet_radius, std::cbrt(0.95) * R, 0.02 * R);
  EXPECT_NEAR(o.roche_limit, 2.44 * o.planet_radius, 0.01 * o.planet_radius);
  EXPECT_NEAR(o.planet_mass, M, 1e-9 * M);
  EXPECT_EQ(o.particles, 200u);
  EXPECT_NEAR(o.mass, m, 1e-9 * m);
}

TEST_F(OrbitingMassOf, NothingWhenTheClumpHasMergedFallsWithinTheLimitOrEscapes) {
  // Merged: the clump's matter inside the planet.
  EXPECT_EQ(orbiting_mass(with_clump(0.5 * R, 0), 0).particles, 0u);
  // In orbit, but inside the Roche limit (2.4 R): tidal disruption's ground, not a moon's.
  EXPECT_EQ(orbiting_mass(with_clump(1.8 * R, circular(1.8 * R)), 0).particles, 0u);
  // Beyond the limit at twice the escape speed sqrt(2 G M / d): it leaves.
  EXPECT_EQ(orbiting_mass(with_clump(7 * R, 2 * std::sqrt(2.0) * circular(7 * R)), 0).particles, 0u);
}

TEST_F(OrbitingMassOf, AClumpInsideThePlanetHasMergedOneOutsideHasNot) {
  // Self-bound either way (the clump is cold and moves as one), so only its place tells.
  const State inside = with_clump(0.5 * R, 0);
  const BoundMass merged = bound_mass(inside, 1);
  EXPECT_EQ(merged.particles, 200u);
  EXPECT_NEAR((merged.centre - Vec3(0.5 * R, 0, 0)).norm(), 0, 0.05 * r);
  EXPECT_TRUE(merged_into(merged, planet_of(inside, 0)));
  // Just outside the planet's 95 % radius (0.983 R), at 1.2 R, and far out on its orbit.
  for (const double distance : {1.2 * R, 7 * R}) {
    const State outside = with_clump(distance, circular(distance));
    EXPECT_FALSE(merged_into(bound_mass(outside, 1), planet_of(outside, 0))) << distance / R;
  }
  // An empty remnant merges into nothing.
  EXPECT_FALSE(merged_into(BoundMass{}, planet_of(inside, 0)));
}

TEST(Outcomes, HotCloudHasNoBoundMass) {
  std::mt19937_64 rng(11);
  State s;
  s.G = G;
  const double M = 1e20, R = 1e6;
  // rms speed 100 x the escape speed, and a softening that keeps close pairs from binding: a
  // particle stays only with |v| below ~1/50 of the rms speed, chance ~1e-6 each.
  add_sphere(s, 400, M, R, Vec3::Zero(), Vec3::Zero(), 100 * std::sqrt(2 * G * M / R), 0, rng);
  s.softening = 0.05 * R;
  const BoundMass bound = bound_mass(s, 0);
  EXPECT_EQ(bound.particles, 0u);
  EXPECT_EQ(bound.mass, 0);
  EXPECT_NEAR(escaping_mass(s), M, 1e-9 * M);
}

TEST(Outcomes, BoundMassCountsOnlyTheBodyAsked) {
  std::mt19937_64 rng(3);
  State s;
  s.G = G;
  add_sphere(s, 300, 1e22, 1e6, Vec3::Zero(), Vec3::Zero(), 10, 0, rng);
  add_sphere(s, 300, 5e21, 1e6, Vec3(5e7, 0, 0), Vec3::Zero(), 10, 1, rng);
  EXPECT_EQ(bound_mass(s, 1).particles, 300u);
  EXPECT_NEAR(bound_mass(s, 1).mass, 5e21, 1e8);
}

TEST(Outcomes, SinkMassAndCentralDensity) {
  State s;
  s.point_mass = {1e30, 2e28, 3e28};
  s.point_is_sink = {0, 1, 1};  // a star (not formed from gas) and two sinks
  s.point_position.assign(3, Vec3::Zero());
  s.point_velocity.assign(3, Vec3::Zero());
  EXPECT_EQ(sink_mass(s).count, 2u);
  EXPECT_DOUBLE_EQ(sink_mass(s).mass, 5e28);
  s.density = {1, 7, 3};
  s.body = {0, 1, 0};
  EXPECT_EQ(central_density(s), 7);
  EXPECT_EQ(central_density(s, 0), 3);
}

}  // namespace
}  // namespace sphlab::analysis
