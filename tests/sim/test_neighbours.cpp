// The octree neighbour search against brute force (thesis eq. 51: r_ij <= max(h_i, h_j)).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "random_sets.hpp"
#include "sim/tree/neighbours.hpp"
#include "sim/tree/octree.hpp"

namespace sphlab::tree {
namespace {

// `pairs`, when given, gets the number of pairs found.
void expect_matches_brute_force(Particles p, int leaf_size, const Domain& domain = {},
                                std::size_t* pairs = nullptr) {
  Octree tree;
  p.permute(tree.build(p.position, leaf_size));
  NeighbourLists lists;
  find_neighbours(tree, p.position, p.smoothing_length, lists, nullptr, domain);
  const auto reference = brute_force_neighbours(p.position, p.smoothing_length, domain);
  ASSERT_EQ(lists.size(), p.size());
  std::size_t total = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::vector<std::uint32_t> found(lists.of(i).begin(), lists.of(i).end());
    std::sort(found.begin(), found.end());
    ASSERT_EQ(found, reference[i]) << "particle " << i;
    total += found.size();
  }
  EXPECT_EQ(lists.total(), total);
  EXPECT_GT(total, p.size());  // the sets are dense enough that lists are not trivially empty
  if (pairs) *pairs = total;
}

TEST(Neighbours, TreeSearchEqualsBruteForceUniform) {
  expect_matches_brute_force(testing::random_cloud(3000, 1, false, 1.0, 0.12), 16);
}

TEST(Neighbours, TreeSearchEqualsBruteForceWithHVaryingHundredfold) {
  expect_matches_brute_force(testing::random_cloud(3000, 2, false, 100.0, 0.005), 16);
}

TEST(Neighbours, TreeSearchEqualsBruteForceClustered) {
  expect_matches_brute_force(testing::random_cloud(3000, 3, true, 100.0, 0.003), 8);
}

TEST(Neighbours, TreeSearchEqualsBruteForceWithCoincidentPoints) {
  Particles p = testing::random_cloud(500, 4, false, 10.0, 0.05);
  for (std::size_t i = 0; i < 100; ++i) p.position[i] = p.position[0];  // a degenerate cell
  expect_matches_brute_force(p, 4);
}

// A periodic box's particles: a uniform cloud filling the box, with h log-uniform from
// h_low up to half the shortest side (Domain::max_support, the most a periodic run allows), and
// particles placed on and next to the faces, edges and corners, where the minimum image
// crosses a face on one, two or three axes at once.
Particles periodic_cloud(const Domain& box, std::size_t n, std::uint64_t seed, double h_low) {
  Particles p = testing::random_cloud(n, seed, false, 1.0, 1.0);
  std::mt19937_64 random(seed + 100);
  std::uniform_real_distribution<double> uniform(0, 1);
  const double h_high = box.max_support();
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 unit = p.position[i];  // in [0, 1)^3
    if (i % 5 == 0) {
      // On a face (0), just inside it (1e-12 of a side), or just below the far face, on each
      // axis at random: corners and edges come out where two or three axes are so placed.
      for (int k = 0; k < 3; ++k) {
        const double where = uniform(random);
        if (where < 0.2)
          unit[k] = 0.0;
        else if (where < 0.4)
          unit[k] = 1e-12;
        else if (where < 0.6)
          unit[k] = 1.0 - 1e-12;
      }
    }
    p.position[i] = box.origin + unit.cwiseProduct(box.box);
    p.smoothing_length[i] = h_low * std::pow(h_high / h_low, uniform(random));
  }
  wrap_into(box, p.position);
  return p;
}

// How many pairs the open-space search finds in the same set: fewer, unless no pair crosses a
// face (which would make the periodic test trivial).
std::size_t open_pairs(const Particles& p) {
  std::size_t total = 0;
  for (const auto& list : brute_force_neighbours(p.position, p.smoothing_length))
    total += list.size();
  return total;
}

TEST(Neighbours, PeriodicTreeSearchEqualsBruteForceWithMinimumImages) {
  Domain cube;
  cube.periodic = true;
  cube.box = Vec3(1, 1, 1);
  cube.origin = Vec3::Zero();
  const Particles p = periodic_cloud(cube, 2000, 6, 0.04);
  std::size_t periodic = 0;
  expect_matches_brute_force(p, 16, cube, &periodic);
  EXPECT_GT(periodic, open_pairs(p) * 11 / 10);  // many pairs are found across the faces only
}

TEST(Neighbours, PeriodicTreeSearchEqualsBruteForceInACuboidOffTheOrigin) {
  // Unequal sides (h up to half the shortest), the box's corner away from the origin, and a
  // clustered distribution's small cells beside the wide ones of the uniform part.
  Domain cuboid;
  cuboid.periodic = true;
  cuboid.box = Vec3(1.0, 0.6, 1.7);
  cuboid.origin = Vec3(-0.35, 2.0, -1.1);
  Particles p = periodic_cloud(cuboid, 3000, 7, 0.01);
  const Particles clumps = testing::random_cloud(1000, 8, true, 1.0, 1.0);
  for (std::size_t i = 0; i < 1000; ++i)  // a clump straddling a corner, after wrapping
    p.position[i] = cuboid.origin + 0.3 * (clumps.position[i] - Vec3::Constant(0.5));
  wrap_into(cuboid, p.position);
  std::size_t periodic = 0;
  expect_matches_brute_force(p, 8, cuboid, &periodic);
  EXPECT_GT(periodic, open_pairs(p) * 11 / 10);
}

TEST(Neighbours, PeriodicSearchWithEveryHAtHalfTheBox) {
  // Every support at the limit: each particle reaches half a side, so every pair within that
  // minimum-image distance, across every face, is found once and only once.
  Domain cube;
  cube.periodic = true;
  cube.box = Vec3(2, 2, 2);
  Particles p = periodic_cloud(cube, 600, 9, 1.0);
  for (double& h : p.smoothing_length) h = cube.max_support();
  expect_matches_brute_force(p, 4, cube);
}

TEST(Periodic, WrappedCoordinatesLieInTheBoxAndInsideOnesKeepTheirBits) {
  Domain box;
  box.periodic = true;
  box.origin = Vec3(-0.5, 10.0, -3.0);
  box.box = Vec3(1.0, 0.3, 7.0);
  std::vector<Vec3> x = {Vec3(-0.5, 10.0, -3.0),
                         Vec3(0.5, 10.3, 4.0),
                         Vec3(-0.5 - 1e-17, 10.3 + 1e-15, 3.999),
                         Vec3(12.25, -4.0, 1e3),
                         Vec3(-7.0, 10.1, -3.0 - 1e-300),
                         Vec3(0.1, 10.2, 0.0)};
  const Vec3 inside = x.back();
  wrap_into(box, x);
  for (const Vec3& v : x)
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(v[k], box.origin[k]) << v.transpose();
      EXPECT_LE(v[k], box.origin[k] + box.box[k]) << v.transpose();
    }
  EXPECT_EQ(x.back(), inside);
  // The far faces are the near ones (10.3 - 10 is a hair above the side 0.3 in doubles).
  EXPECT_EQ(x[1].x(), -0.5);
  EXPECT_NEAR(x[1].y(), 10.0, 1e-14);
  EXPECT_EQ(x[1].z(), -3.0);
  EXPECT_NEAR(x[3].x(), 0.25, 1e-14);  // 12.25 is 12.75 sides above the corner at -0.5
  // Open space moves nothing, and a NaN stays a NaN for the health check.
  std::vector<Vec3> open = {Vec3(1e9, -1e9, 0)};
  wrap_into(Domain{}, open);
  EXPECT_EQ(open[0], Vec3(1e9, -1e9, 0));
  std::vector<Vec3> bad = {Vec3(std::nan(""), 0, 0)};
  wrap_into(box, bad);
  EXPECT_TRUE(std::isnan(bad[0].x()));
}

TEST(Octree, HoldsEveryPointExactlyOnce) {
  Particles p = testing::random_cloud(5000, 5, true);
  Octree tree;
  const auto order = tree.build(p.position, 12);
  std::vector<int> seen(p.size(), 0);
  for (const auto k : order) ++seen[k];
  EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int s) { return s == 1; }));
  p.permute(order);
  std::vector<int> covered(p.size(), 0);
  for (const auto leaf : tree.leaves()) {
    const auto& node = tree.nodes()[leaf];
    EXPECT_LE(node.count(), 12u);
    for (auto i = node.begin; i < node.end; ++i) {
      ++covered[i];
      for (int k = 0; k < 3; ++k) {
        EXPECT_GE(p.position[i][k], node.box_min[k]);
        EXPECT_LE(p.position[i][k], node.box_max[k]);
      }
    }
  }
  EXPECT_TRUE(std::all_of(covered.begin(), covered.end(), [](int c) { return c == 1; }));
}

}  // namespace
}  // namespace sphlab::tree
