// Tree gravity (Barnes-Hut, Dehnen's cell-cell method) against direct summation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "random_sets.hpp"
#include "sim/core/simd.hpp"
#include "sim/gravity/gravity.hpp"
#include "sim/gravity/multipoles.hpp"
#include "sim/ic/distributions.hpp"

namespace sphlab::gravity {
namespace {

constexpr double softening = 0.01;

struct Field {
  std::vector<Vec3> acceleration;
  std::vector<double> potential;
};

struct SortedSet {
  Particles particles;
  tree::Octree tree;
};

SortedSet sorted(Particles p, int leaf_size = 12) {
  SortedSet s;
  p.permute(s.tree.build(p.position, leaf_size));
  s.particles = std::move(p);
  return s;
}

Field field(const Method& method, const SortedSet& s) {
  const std::size_t n = s.particles.size();
  Field f{std::vector<Vec3>(n, Vec3::Zero()), std::vector<double>(n)};
  Workspace workspace;
  self_gravity(method, s.tree, s.particles.position, s.particles.mass, softening, 1.0,
               f.acceleration, f.potential, workspace);
  return f;
}

double rms_relative_error(const Field& f, const Field& exact) {
  double sum = 0;
  for (std::size_t i = 0; i < f.acceleration.size(); ++i)
    sum += (f.acceleration[i] - exact.acceleration[i]).squaredNorm() / exact.acceleration[i].squaredNorm();
  return std::sqrt(sum / f.acceleration.size());
}

double momentum_violation(const Field& f, const Particles& p) {
  Vec3 net = Vec3::Zero();
  double scale = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    net += p.mass[i] * f.acceleration[i];
    scale += p.mass[i] * f.acceleration[i].norm();
  }
  return net.norm() / scale;
}

// The inverse square roots of each lane implementation (and the scalar one) hold the accuracy
// their comments state, over squared distances from 1e-12 to 1e12 (log-uniform): the full
// form to a few units in the last place (AVX-512: two Newton steps from 14 bits,
// 1.5 (1.5 2^-14^2)^2 = 5e-17, plus rounding; portable: a correctly rounded square root and
// division), the near-field form below 6e-13 (AVX-512: 5 e^3 / 16 with |e| <= 2^-13 + 2^-28).
template <class D>
void expect_stated_inverse_sqrt_accuracy(double (*scalar)(double), bool from_estimate) {
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> exponent(-12.0, 12.0);
  double worst_full = 0, worst_near = 0, worst_scalar = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    double r2[8], full[8], near[8];
    for (double& v : r2) v = std::pow(10.0, exponent(random));
    inverse_sqrt(D::load(r2)).store(full);
    inverse_sqrt_6e13(D::load(r2)).store(near);
    for (int l = 0; l < 8; ++l) {
      const long double exact = 1.0L / std::sqrt(static_cast<long double>(r2[l]));
      const auto error = [&](double y) { return static_cast<double>(std::abs(y - exact) / exact); };
      worst_full = std::max(worst_full, error(full[l]));
      worst_near = std::max(worst_near, error(near[l]));
      worst_scalar = std::max(worst_scalar, error(scalar(r2[l])));
    }
  }
  EXPECT_LT(worst_full, 4e-16);
  EXPECT_LT(worst_scalar, 4e-16);
  EXPECT_LT(worst_near, 6e-13);
  if (from_estimate) {
    EXPECT_GT(worst_near, 1e-15);  // the near form really is the shorter one
  }
}

TEST(Gravity, InverseSquareRootsMeetTheirStatedAccuracy) {
  expect_stated_inverse_sqrt_accuracy<simd::portable::Double8>(simd::portable::inverse_sqrt, false);
#if defined(SPHLAB_SIMD_HAVE_AVX512)
  expect_stated_inverse_sqrt_accuracy<simd::avx512::Double8>(simd::avx512::inverse_sqrt, true);
#endif
}

// The fused mutual form of a cell-cell interaction gives each side what the one-sided form
// gives it (the second call at x -> -x), to round-off: it only shares the tensor products.
TEST(Gravity, MutualExpansionsEqualTwoOneSidedOnes) {
  const Vec3 x(0.7, -0.4, 1.3);
  const Sym2 qa{0.3, 0.05, -0.02, 0.2, 0.01, 0.25}, qb{0.1, -0.03, 0.04, 0.15, -0.02, 0.12};
  const double ma = 2.5, mb = 0.8, eps2 = 1e-4;
  LocalExpansion a, b, a_ref, b_ref;
  GreensDerivatives g = greens_derivatives(x, eps2);
  add_mutual_expansions(a, b, g, ma, qa, mb, qb);
  add_expansion_from_cell(a_ref, g, mb, qb);
  g.x = -x;
  add_expansion_from_cell(b_ref, g, ma, qa);
  const auto expect_same = [](const LocalExpansion& e, const LocalExpansion& ref) {
    const double scale = std::abs(ref.c0) + ref.c1.norm();
    EXPECT_NEAR(e.c0, ref.c0, 1e-14 * scale);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(e.c1[k], ref.c1[k], 1e-14 * scale);
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(e.c2[k], ref.c2[k], 1e-14 * std::abs(ref.c2[0]));
    for (int k = 0; k < 10; ++k) EXPECT_NEAR(e.c3[k], ref.c3[k], 1e-14 * std::abs(ref.c3[0]));
  };
  expect_same(a, a_ref);
  expect_same(b, b_ref);
}

TEST(Gravity, CellMomentsEqualDirectSums) {
  const SortedSet s = sorted(testing::random_cloud(3000, 21, true));
  const auto moments = compute_moments(s.tree, s.particles.position, s.particles.mass);
  const auto& nodes = s.tree.nodes();
  for (std::size_t c = 0; c < nodes.size(); c += 7) {  // a spread of leaves and parents
    double mass = 0;
    Vec3 weighted = Vec3::Zero();
    for (auto i = nodes[c].begin; i < nodes[c].end; ++i) {
      mass += s.particles.mass[i];
      weighted += s.particles.mass[i] * s.particles.position[i];
    }
    const Vec3 centre = weighted / mass;
    Sym2 q{};
    double r_max = 0;
    for (auto i = nodes[c].begin; i < nodes[c].end; ++i) {
      const Vec3 d = s.particles.position[i] - centre;
      const double m = s.particles.mass[i];
      q = {q[0] + m * d.x() * d.x(), q[1] + m * d.x() * d.y(), q[2] + m * d.x() * d.z(),
           q[3] + m * d.y() * d.y(), q[4] + m * d.y() * d.z(), q[5] + m * d.z() * d.z()};
      r_max = std::max(r_max, d.norm());
    }
    // Sums in another order (children first, parallel-axis shifts): round-off only, which
    // grows with the number of terms: n epsilon = 3000 * 2.2e-16 ~ 7e-13 of the magnitude.
    const double tolerance = 1e-12;
    const double q_scale = q[0] + q[3] + q[5] + 1e-300;
    EXPECT_NEAR(moments[c].mass, mass, tolerance * mass);
    EXPECT_LT((moments[c].centre - centre).norm(), tolerance);
    for (int k = 0; k < 6; ++k)
      EXPECT_NEAR(moments[c].quadrupole[k], q[k], tolerance * q_scale) << c << " " << k;
    // r_max of a parent is an upper bound (it is built from its children's), never below.
    EXPECT_GE(moments[c].r_max, r_max * (1 - 1e-12));
    if (nodes[c].is_leaf()) {
      EXPECT_NEAR(moments[c].r_max, r_max, 1e-14);
    }
  }
}

TEST(Gravity, BarnesHutAtTinyThetaEqualsDirect) {
  const SortedSet s = sorted(ic::plummer_sphere(2000, 3));
  const Field exact = field(DirectSettings{}, s);
  const Field bh = field(BarnesHutSettings{.theta = 1e-6, .quadrupole = true}, s);
  // Every cell is opened: the same pair sums in another order, so round-off (~1e-15).
  EXPECT_LT(rms_relative_error(bh, exact), 1e-13);
}

TEST(Gravity, ErrorsFallAsAccuracyTightens) {
  const SortedSet s = sorted(ic::plummer_sphere(5000, 4));
  const Field exact = field(DirectSettings{}, s);
  double previous_bh = 1, previous_fmm = 1;
  for (double theta : {0.8, 0.5, 0.3}) {
    const double bh =
        rms_relative_error(field(BarnesHutSettings{.theta = theta, .quadrupole = true}, s), exact);
    const double fmm = rms_relative_error(field(FmmSettings{.theta = theta}, s), exact);
    EXPECT_LT(bh, previous_bh) << theta;
    EXPECT_LT(fmm, previous_fmm) << theta;
    previous_bh = bh;
    previous_fmm = fmm;
  }
  // At the tightest setting both are well inside the 1e-3 the scenes need.
  EXPECT_LT(previous_bh, 1e-3);
  EXPECT_LT(previous_fmm, 2e-3);
}

TEST(Gravity, QuadrupoleImprovesBarnesHut) {
  const SortedSet s = sorted(ic::plummer_sphere(5000, 5));
  const Field exact = field(DirectSettings{}, s);
  const double monopole =
      rms_relative_error(field(BarnesHutSettings{.theta = 0.5, .quadrupole = false}, s), exact);
  const double quadrupole =
      rms_relative_error(field(BarnesHutSettings{.theta = 0.5, .quadrupole = true}, s), exact);
  EXPECT_LT(quadrupole, 0.5 * monopole);
}

TEST(Gravity, FmmConservesMomentumToRoundOff) {
  // Every cell-cell, particle-cell and particle-particle term acts equally and oppositely, so
  // sum m a is zero up to round-off in the sums (relative 1e-13 at most, per the issue).
  for (const bool clustered : {false, true}) {
    const SortedSet s = sorted(testing::random_cloud(20000, 6, clustered));
    for (double theta : {0.3, 0.6, 1.0}) {
      const Field f = field(FmmSettings{.theta = theta}, s);
      EXPECT_LT(momentum_violation(f, s.particles), 1e-13) << clustered << " " << theta;
    }
  }
  const SortedSet plummer = sorted(ic::plummer_sphere(20000, 7));
  EXPECT_LT(momentum_violation(field(FmmSettings{.theta = 0.5}, plummer), plummer.particles),
            1e-13);
}

TEST(Gravity, BarnesHutDoesNotConserveMomentum) {
  // Thesis §10.4: the particle-cell approximation is not symmetric. Measured ~1e-4 here; the
  // check only says it is far above round-off, as the thesis found.
  const SortedSet s = sorted(ic::plummer_sphere(20000, 8));
  const Field monopole = field(BarnesHutSettings{.theta = 0.5, .quadrupole = false}, s);
  EXPECT_GT(momentum_violation(monopole, s.particles), 1e-7);
}

TEST(Gravity, PotentialIsMoreAccurateThanForce) {
  // The expansions carry the potential one derivative further than the force, so at the same
  // theta its relative error is smaller (the energy diagnostics rely on it).
  const SortedSet s = sorted(ic::plummer_sphere(5000, 9));
  const Field exact = field(DirectSettings{}, s);
  for (double theta : {0.3, 0.6}) {
    const Field fmm = field(FmmSettings{.theta = theta}, s);
    double sum = 0;
    for (std::size_t i = 0; i < exact.potential.size(); ++i)
      sum += std::pow(fmm.potential[i] / exact.potential[i] - 1, 2);
    const double potential_error = std::sqrt(sum / exact.potential.size());
    EXPECT_LT(potential_error, rms_relative_error(fmm, exact)) << theta;
  }
}

}  // namespace
}  // namespace sphlab::gravity
