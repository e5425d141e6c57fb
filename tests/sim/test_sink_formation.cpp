// Sink formation (thesis §7.3, sim/sinks/formation.hpp): a dense, converging, bound clump at a
// potential minimum becomes a sink; each of the conditions alone refuses one.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "sim/core/active_set.hpp"
#include "sim/gravity/softening.hpp"
#include "sim/sinks/formation.hpp"
#include "sim/tree/neighbours.hpp"
#include "sim/tree/octree.hpp"

namespace sphlab::sinks {
namespace {

constexpr double G = 1, softening = 0.05, spacing = 0.1;

// A 5x5x5 lattice of unit masses falling in (v = -x), densest at the centre, with its
// softened potential; only the central particle is above the density threshold.
struct Clump {
  Particles gas;
  tree::Octree tree;
  tree::NeighbourLists neighbours;
  SinkSettings settings;
  std::size_t centre = 0;

  Clump() {
    for (int x = -2; x <= 2; ++x)
      for (int y = -2; y <= 2; ++y)
        for (int z = -2; z <= 2; ++z) {
          const std::size_t i = gas.size();
          gas.resize(i + 1);
          gas.position[i] = spacing * Vec3(x, y, z);
        }
    gas.permute(tree.build(gas.position, 32));
    for (std::size_t i = 0; i < gas.size(); ++i) {
      const Vec3& r = gas.position[i];
      gas.mass[i] = 1;
      gas.smoothing_length[i] = 2.5 * spacing;
      gas.velocity[i] = -r;
      gas.density[i] = 100 - r.squaredNorm() / (spacing * spacing);
      gas.pressure[i] = 1e-3 * gas.density[i];
      gas.velocity_divergence[i] = -3;
      if (r.squaredNorm() < 1e-12) centre = i;
    }
    compute_potential();
    tree::find_neighbours(tree, gas.position, gas.smoothing_length, neighbours);
    settings.enabled = true;
    settings.density_threshold = 99.5;  // the centre has 100, the next 99
    settings.accretion_radius = 1.5 * spacing;
  }

  void compute_potential() {
    for (std::size_t i = 0; i < gas.size(); ++i) {
      gas.potential[i] = 0;
      for (std::size_t j = 0; j < gas.size(); ++j)
        if (j != i)
          gas.potential[i] -=
              G * gas.mass[j] *
              gravity::plummer((gas.position[i] - gas.position[j]).squaredNorm(),
                               softening * softening)
                  .inverse_distance;
    }
  }

  AccretionResult form(std::vector<PointMass>& points) {
    ActiveSet candidates;
    candidates.select_all(gas.size());
    std::vector<char> absorbed(gas.size(), 0);
    return form_sinks(gas, points, neighbours, candidates, settings, softening, G, absorbed);
  }
  AccretionResult form() {
    std::vector<PointMass> points;
    return form(points);
  }
};

TEST(SinkFormation, ADenseConvergingBoundClumpAtAPotentialMinimumFormsOneSink) {
  Clump clump;
  std::vector<PointMass> points;
  const AccretionResult result = clump.form(points);
  EXPECT_EQ(result.sinks_formed, 1u);
  // The centre and its 6 face and 12 edge neighbours lie inside 1.5 spacings.
  EXPECT_EQ(result.absorbed, 19u);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_NEAR(points[0].mass, 19, 1e-12);
  EXPECT_LT(points[0].position.norm(), 1e-12);  // the group is symmetric about the centre
}

TEST(SinkFormation, BelowTheDensityThresholdNoSinkForms) {
  Clump clump;
  clump.settings.density_threshold = 100.5;
  EXPECT_EQ(clump.form().sinks_formed, 0u);
}

TEST(SinkFormation, InsideAPointMassesAccretionRadiusNoSinkForms) {
  Clump clump;
  PointMass planet;
  planet.position = Vec3(0.05, 0, 0);
  planet.mass = 1;
  planet.accretion_radius = 0.1;  // holds the centre
  std::vector<PointMass> points{planet};
  EXPECT_EQ(clump.form(points).sinks_formed, 0u);
  EXPECT_EQ(points.size(), 1u);
}

TEST(SinkFormation, ADivergingFlowFormsNoSink) {
  Clump clump;
  clump.gas.velocity_divergence[clump.centre] = 3;
  EXPECT_EQ(clump.form().sinks_formed, 0u);
}

TEST(SinkFormation, AwayFromThePotentialMinimumNoSinkForms) {
  Clump clump;
  const std::uint32_t neighbour = clump.neighbours.of(clump.centre).front() == clump.centre
                                      ? clump.neighbours.of(clump.centre)[1]
                                      : clump.neighbours.of(clump.centre).front();
  clump.gas.potential[neighbour] = clump.gas.potential[clump.centre] - 1;
  EXPECT_EQ(clump.form().sinks_formed, 0u);
}

TEST(SinkFormation, AnUnboundGroupFormsNoSink) {
  // The 19 particles' softened pair energy is -1.02e3; scattered velocities of ~30 in each
  // component give them about 1e4 of kinetic energy about their centre of mass.
  Clump clump;
  for (std::size_t i = 0; i < clump.gas.size(); ++i)
    clump.gas.velocity[i] = 30 * Vec3(std::sin(7.0 * i), std::cos(5.0 * i), std::sin(3.0 * i + 1));
  EXPECT_EQ(clump.form().sinks_formed, 0u);
}

TEST(SinkFormation, HotGasIsNotBound) {
  // Thermal support (3/2) P / rho = 100 per unit mass in each of the 19: 1.9e3 > 1.02e3.
  Clump clump;
  for (std::size_t i = 0; i < clump.gas.size(); ++i)
    clump.gas.pressure[i] = 100 * clump.gas.density[i] / 1.5;
  EXPECT_EQ(clump.form().sinks_formed, 0u);
}

}  // namespace
}  // namespace sphlab::sinks
