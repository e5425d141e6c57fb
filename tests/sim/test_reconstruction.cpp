// The viscosity's velocity reconstruction (sim/hydro/forces.hpp's reconstructed_approach, with
// the gradient of sim/hydro/velocity_gradient.hpp): exact gradients of linear fields, no
// viscosity in linear flows, dissipation kept where streams collide, and the pair terms still
// conserving momentum and energy.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "sim/hydro/density.hpp"
#include "sim/hydro/forces.hpp"
#include "sim/hydro/velocity_gradient.hpp"
#include "sim/tree/neighbours.hpp"
#include "sim/tree/octree.hpp"

namespace sphlab {
namespace {

using Kernel = kernels::WendlandC4;

// Uniform random points in the unit cube, h = 0.25 (some 250 neighbours inside, half that at a
// corner), so every neighbourhood spans three dimensions, one-sided ones at the faces included.
struct Gas {
  Particles p;
  tree::NeighbourLists lists;
};

Gas random_gas(std::size_t n, std::uint64_t seed,
               const std::function<Vec3(const Vec3&)>& velocity) {
  Gas g;
  g.p.resize(n);
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(0, 1);
  for (std::size_t i = 0; i < n; ++i) {
    g.p.position[i] = Vec3(uniform(random), uniform(random), uniform(random));
    g.p.mass[i] = 1.0 / static_cast<double>(n);
    g.p.smoothing_length[i] = 0.25;
    g.p.id[i] = static_cast<std::uint32_t>(i);
  }
  tree::Octree tree;
  g.p.permute(tree.build(g.p.position));
  for (std::size_t i = 0; i < n; ++i) g.p.velocity[i] = velocity(g.p.position[i]);
  tree::find_neighbours(tree, g.p.position, g.p.smoothing_length, g.lists);
  hydro::compute_density<Kernel>(g.p, g.lists);
  for (std::size_t i = 0; i < n; ++i) {
    g.p.pressure[i] = 0;  // the viscosity alone: the heating is all Pi_ij's
    g.p.sound_speed[i] = 1;
  }
  hydro::compute_velocity_gradient<Kernel>(g.p, g.lists);
  return g;
}

const Mat3 shear_and_compression =
    (Mat3() << -0.7, 0.4, 0.1, 0.2, -1.1, 0.3, -0.5, 0.6, -0.4).finished();

// A linear flow plus noise of 0.3: gradients of both signs and limiters between 0 and 1.
Gas noisy_linear_gas(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> gaussian(0, 0.3);
  return random_gas(n, seed, [&](const Vec3& x) {
    return Vec3(shear_and_compression * x +
                Vec3(gaussian(random), gaussian(random), gaussian(random)));
  });
}

TEST(VelocityGradient, IsExactForALinearFieldOnAnIrregularCloud) {
  const Vec3 drift(0.3, -0.2, 0.5);
  const Gas g =
      random_gas(3000, 1, [&](const Vec3& x) { return Vec3(shear_and_compression * x + drift); });
  // For v = A x + b every sum is A C_i exactly in real arithmetic; what is left is ~250 terms'
  // summation round-off times C_i's condition number (tens for a one-sided corner), far below
  // 1e-10 of |A|, while the plain SPH estimate is off by the kernel's discretisation error, a
  // few per cent in the interior and tens at the faces.
  for (std::size_t i = 0; i < g.p.size(); ++i)
    ASSERT_LT((g.p.velocity_gradient[i] - shear_and_compression).norm(),
              1e-10 * shear_and_compression.norm())
        << i << " at " << g.p.position[i].transpose();
}

TEST(VelocityGradient, LanesEqualTheScalarSumsToRoundOff) {
  Gas g = noisy_linear_gas(3000, 21);
  Particles scalar = g.p, lanes = g.p;
  hydro::compute_velocity_gradient_scalar<Kernel>(scalar, g.lists);
  hydro::compute_velocity_gradient<Kernel>(lanes, g.lists);
  ActiveSet active;
  active.select(g.p.size(), [](std::size_t i) { return i % 4 == 1; });
  Particles subset = g.p;
  subset.velocity_gradient.assign(subset.size(), Mat3::Constant(7.0));
  hydro::compute_velocity_gradient<Kernel>(subset, g.lists, &active);
  // The sums of ~250 terms in eight partial sums against one: ~250 eps of the sum of their
  // magnitudes, |v_ij| |x_ij| |F| m / rho summed, which is |C| |v_ij| / |x_ij|, of the order of
  // the noise's 0.3 / h; the inverse of C (condition number tens at the faces) multiplies it.
  const double scale = 0.3 / 0.25;
  for (std::size_t i = 0; i < g.p.size(); ++i) {
    ASSERT_LT((lanes.velocity_gradient[i] - scalar.velocity_gradient[i]).norm(), 1e-11 * scale)
        << i;
    if (active.contains(i))
      ASSERT_LT((subset.velocity_gradient[i] - scalar.velocity_gradient[i]).norm(), 1e-11 * scale)
          << i;
    else
      ASSERT_EQ(subset.velocity_gradient[i], Mat3::Constant(7.0)) << i;  // left as it was
  }
}

// The largest |mu_ij| and the viscous heating of each particle, with and without the
// reconstruction.
struct Viscous {
  double max_mu = 0, heating = 0;
};
Viscous viscous(const Gas& g, bool reconstruct) {
  hydro::Viscosity visc;
  visc.reconstruct_velocity = reconstruct;
  Particles p = g.p;
  hydro::compute_hydro_forces<Kernel>(p, g.lists, visc);
  Viscous v;
  for (std::size_t i = 0; i < p.size(); ++i) {
    v.max_mu = std::max(v.max_mu, p.max_mu[i]);
    v.heating += p.mass[i] * p.internal_energy_rate[i];
  }
  return v;
}

TEST(Reconstruction, LinearFlowsMeetNoViscosity) {
  const Vec3 spin(0.3, -1.0, 0.6);
  const std::function<Vec3(const Vec3&)> flows[] = {
      [](const Vec3& x) { return Vec3(-x); },                          // uniform infall
      [](const Vec3& x) { return Vec3(x.y(), 0, 0); },                 // shear
      [&](const Vec3& x) { return Vec3(spin.cross(x)); },              // rotation
      [](const Vec3& x) { return Vec3(shear_and_compression * x); }};  // all at once
  for (std::size_t k = 0; k < std::size(flows); ++k) {
    const Gas g = random_gas(2000, 2 + k, flows[k]);
    const Viscous plain = viscous(g, false), reconstructed = viscous(g, true);
    // Velocity differences are of order |grad v| h = 0.25 here, and so is mu without the
    // reconstruction (the rotation alone has no approaching pairs, hence no mu, either way).
    if (k != 2) {
      EXPECT_GT(plain.max_mu, 0.02) << k;
      EXPECT_GT(plain.heating, 0) << k;
    }
    // With it every pair's reconstructed v_ij . x_ij is zero to the gradient's round-off
    // (1e-10 above) times r^2.
    EXPECT_LT(reconstructed.max_mu, 1e-9) << k;
    EXPECT_LT(std::abs(reconstructed.heating), 1e-9 * std::max(plain.heating, 1.0)) << k;
  }
}

TEST(Reconstruction, CollidingStreamsAreStillDissipated) {
  // Two streams meeting at x = 0.5: the velocity jumps there and is uniform either side. The
  // reconstruction takes away what a linear fit of the jump explains, and the limiter some of
  // that back where a pair's two slopes differ: over four random placements the jump heats at
  // 0.41 to 0.44 of the plain rate (0.34 with Phi = 1 everywhere). Below 0.3 a shock would be
  // losing its dissipation, the failure to catch; at 0 (a reconstruction past the jump) it
  // would pass through undamped.
  const Gas g = random_gas(3000, 7, [](const Vec3& x) { return Vec3(x.x() < 0.5 ? 1 : -1, 0, 0); });
  const Viscous plain = viscous(g, false), reconstructed = viscous(g, true);
  EXPECT_GT(plain.heating, 0);
  EXPECT_GT(reconstructed.max_mu, 0.5 * plain.max_mu);
  EXPECT_GT(reconstructed.heating, 0.3 * plain.heating);
  EXPECT_LT(reconstructed.heating, plain.heating);
}

// van Leer's limiter on one pair with isotropic gradients a I and b I and |x_ij| = 1, where
// s_i = a and s_j = b: Phi = 4 a b / (a + b)^2, so the approach loses Phi (a + b) / 2 =
// 2 a b / (a + b), the harmonic mean of the two slopes; nothing where they disagree in sign.
TEST(Reconstruction, LimiterIsVanLeersAndSymmetricInThePair) {
  const Vec3 x_ij = Vec3(2, -1, 2) / 3;  // unit length
  const double v_dot_r = -0.8;
  const auto approach = [&](double a, double b, const Vec3& r) {
    return hydro::reconstructed_approach(v_dot_r, r, a * Mat3::Identity(), b * Mat3::Identity());
  };
  const double eps = 1e-15;
  EXPECT_NEAR(approach(-0.8, -0.8, x_ij), 0, eps);  // a linear infall: nothing left
  EXPECT_NEAR(approach(-0.6, -0.2, x_ij), v_dot_r - 2 * 0.12 / -0.8, eps);
  EXPECT_NEAR(approach(0.5, 2.0, x_ij), v_dot_r - 2 * 1.0 / 2.5, eps);
  EXPECT_EQ(approach(-0.6, 0.3, x_ij), v_dot_r);  // slopes of opposite sign: a local extremum
  EXPECT_EQ(approach(-0.6, 0.0, x_ij), v_dot_r);
  // The pair seen from j: x_ji = -x_ij, the gradients swapped, the same approach to the bit.
  EXPECT_EQ(approach(-0.6, -0.2, x_ij), approach(-0.2, -0.6, -x_ij));
}

TEST(Reconstruction, ConservesMomentumAndEnergyToRoundOff) {
  Gas g = noisy_linear_gas(2000, 11);
  for (std::size_t i = 0; i < g.p.size(); ++i) {
    g.p.pressure[i] = 0.4 * g.p.density[i] * g.p.density[i];
    g.p.sound_speed[i] = std::sqrt(0.8 * g.p.density[i]);
  }
  hydro::Viscosity visc;
  visc.reconstruct_velocity = true;
  hydro::compute_hydro_forces<Kernel>(g.p, g.lists, visc);
  Vec3 force = Vec3::Zero();
  double force_scale = 0, power = 0, power_scale = 0;
  for (std::size_t i = 0; i < g.p.size(); ++i) {
    const double m = g.p.mass[i];
    force += m * g.p.acceleration[i];
    force_scale += m * g.p.acceleration[i].norm();
    const double work = g.p.velocity[i].dot(g.p.acceleration[i]);
    power += m * (work + g.p.internal_energy_rate[i]);
    power_scale += m * (std::abs(work) + std::abs(g.p.internal_energy_rate[i]));
  }
  // Each pair's terms cancel exactly in real arithmetic (mu_ij symmetric, the heating taking
  // the true v_ij); what is left is summation round-off, ~250 eps.
  EXPECT_LT(force.norm(), 1e-13 * force_scale);
  EXPECT_LT(std::abs(power), 1e-13 * power_scale);
}

}  // namespace
}  // namespace sphlab
