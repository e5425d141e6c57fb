#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "sim/core/parallel.hpp"
#include "sim/core/particles.hpp"

namespace sphlab {
namespace {

// Every field holds a value that names the particle and the field, so that a permutation that
// moved the wrong elements, or handed one field's array to another of its type, shows.
Particles labelled(std::size_t n) {
  Particles p;
  p.resize(n);
  p.velocity_gradient.resize(n);  // an optional field, present here
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i);
    p.position[i] = Vec3(x, x + 0.1, x + 0.2);
    p.velocity[i] = Vec3(-x, -x - 0.1, -x - 0.2);
    p.acceleration[i] = Vec3(2 * x, 0, 0);
    p.previous_acceleration[i] = Vec3(3 * x, 0, 0);
    p.mass[i] = x + 0.5;
    p.density[i] = x + 0.25;
    p.smoothing_length[i] = x + 0.75;
    p.potential[i] = -x;
    p.id[i] = static_cast<std::uint32_t>(i);
    p.neighbour_count[i] = static_cast<std::uint32_t>(i % 1000);
    p.step_begin[i] = static_cast<std::int64_t>(i);
    p.step_end[i] = static_cast<std::int64_t>(2 * i);
    p.time_bin[i] = static_cast<std::uint8_t>(i % 40);
    p.body[i] = static_cast<std::uint16_t>(i % 7);
    p.velocity_gradient[i] = x * Mat3::Identity();
  }
  return p;
}

void expect_particle(const Particles& p, std::size_t k, std::size_t i) {
  const double x = static_cast<double>(i);
  ASSERT_EQ(p.position[k], Vec3(x, x + 0.1, x + 0.2)) << k;
  ASSERT_EQ(p.velocity[k], Vec3(-x, -x - 0.1, -x - 0.2)) << k;
  ASSERT_EQ(p.acceleration[k], Vec3(2 * x, 0, 0)) << k;
  ASSERT_EQ(p.previous_acceleration[k], Vec3(3 * x, 0, 0)) << k;
  ASSERT_EQ(p.mass[k], x + 0.5) << k;
  ASSERT_EQ(p.density[k], x + 0.25) << k;
  ASSERT_EQ(p.smoothing_length[k], x + 0.75) << k;
  ASSERT_EQ(p.potential[k], -x) << k;
  ASSERT_EQ(p.id[k], i) << k;
  ASSERT_EQ(p.neighbour_count[k], i % 1000) << k;
  ASSERT_EQ(p.step_begin[k], static_cast<std::int64_t>(i)) << k;
  ASSERT_EQ(p.step_end[k], static_cast<std::int64_t>(2 * i)) << k;
  ASSERT_EQ(p.time_bin[k], i % 40) << k;
  ASSERT_EQ(p.body[k], i % 7) << k;
  ASSERT_EQ(p.velocity_gradient[k], x * Mat3::Identity()) << k;
}

// Three permutations in a row through one scratch (its arrays then hold earlier fields' old
// buffers), on a set small enough for one thread and one large enough for the threaded copy.
TEST(Particles, PermutingThroughKeptScratchMovesEveryFieldWhole) {
  for (const std::size_t n : {std::size_t{1000}, std::size_t{light_parallel_threshold + 1000}}) {
    Particles p = labelled(n);
    Particles::PermuteScratch scratch;
    std::vector<std::size_t> holds(n);  // holds[k]: the particle now at index k
    std::iota(holds.begin(), holds.end(), 0);
    std::mt19937 random(7);
    for (int round = 0; round < 3; ++round) {
      std::vector<std::uint32_t> order(n);
      std::iota(order.begin(), order.end(), 0u);
      std::shuffle(order.begin(), order.end(), random);
      p.permute(order, scratch);
      std::vector<std::size_t> next(n);
      for (std::size_t k = 0; k < n; ++k) next[k] = holds[order[k]];
      holds.swap(next);
    }
    for (std::size_t k = 0; k < n; ++k) expect_particle(p, k, holds[k]);
    ASSERT_EQ(p.size(), n);
    ASSERT_EQ(p.omega.size(), n);  // fields not set above keep their length too
  }
}

// An optional field (Particles::velocity_gradient) is absent until a module allocates it,
// stays absent through every operation, and once present follows each particle like the rest.
TEST(Particles, AnOptionalFieldIsAbsentOrWholeThroughEveryOperation) {
  Particles absent;
  absent.resize(50);
  EXPECT_TRUE(absent.velocity_gradient.empty());
  EXPECT_EQ(absent.omega.size(), 50u);
  std::vector<std::uint32_t> reverse(50);
  std::iota(reverse.rbegin(), reverse.rend(), 0u);
  absent.permute(reverse);
  std::vector<char> every_third(50, 0);
  for (std::size_t i = 0; i < 50; i += 3) every_third[i] = 1;
  absent.remove_if(every_third);
  const Particles copy = absent;
  absent.append(copy);
  EXPECT_EQ(absent.size(), 66u);
  EXPECT_TRUE(absent.velocity_gradient.empty());

  // Present on one side of an append: zeros for the particles of the side without it.
  Particles present = labelled(10);
  present.append(absent);
  ASSERT_EQ(present.velocity_gradient.size(), 76u);
  EXPECT_EQ(present.velocity_gradient[9], 9.0 * Mat3::Identity());
  EXPECT_EQ(present.velocity_gradient[75], Mat3::Zero());
  Particles later = absent;
  later.append(labelled(10));
  ASSERT_EQ(later.velocity_gradient.size(), 76u);
  EXPECT_EQ(later.velocity_gradient[0], Mat3::Zero());
  EXPECT_EQ(later.velocity_gradient[75], 9.0 * Mat3::Identity());
  // Removing and resizing keep it whole.
  std::vector<char> first_ten(76, 0);
  std::fill(first_ten.begin(), first_ten.begin() + 10, 1);
  present.remove_if(first_ten);
  EXPECT_EQ(present.velocity_gradient.size(), 66u);
  present.resize(70);
  EXPECT_EQ(present.velocity_gradient.size(), 70u);
  EXPECT_EQ(present.velocity_gradient[69], Mat3::Zero());
}

}  // namespace
}  // namespace sphlab
