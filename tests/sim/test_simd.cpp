// The two lane implementations of sim/core/simd.hpp against each other, and the near-field sums
// of sim/gravity/direct_kernels.hpp in both their forms: the lane form that -march=native builds
// here run, and the loop form of builds with the portable lanes (test_sim_portable runs the
// physics tests on those).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "sim/core/simd.hpp"
#include "sim/gravity/direct_kernels.hpp"

namespace sphlab::simd {
namespace {

// Everything each lane operation gives for one set of inputs, as plain numbers.
struct Outcome {
  std::array<double, 8> loaded{}, sum{}, difference{}, product{}, maximum{}, fused{}, fused_neg{},
      fused_sub{}, masked_fused{}, selected{}, zeroed{}, quotient{}, root{}, gathered{};
  std::array<double, 12> stored{}, compressed{};
  std::array<double, 4> reduced4{};
  double reduced = 0;
  Mask lt = 0, le = 0, gt = 0, unequal = 0;
  std::array<std::uint32_t, 8> sequence{}, compressed_index{}, index_loaded{}, index_scaled{};
};

template <class D, class I>
Outcome apply_all(const double* a, const double* b, const double* c, Mask k) {
  Outcome o;
  const D x = D::load(a), y = D::load(b), z = D::load(c);
  D::load(k, a).store(o.loaded.data());
  (x + y).store(o.sum.data());
  (x - y).store(o.difference.data());
  (x * y).store(o.product.data());
  max(x, y).store(o.maximum.data());
  fma(x, y, z).store(o.fused.data());
  fnma(x, y, z).store(o.fused_neg.data());
  fms(x, y, z).store(o.fused_sub.data());
  masked_fma(k, x, y, z).store(o.masked_fused.data());
  select(k, x, y).store(o.selected.data());
  zero_unless(k, x).store(o.zeroed.data());
  o.stored.fill(-1.0);
  x.store(k, o.stored.data() + 2);
  o.compressed.fill(-1.0);
  x.compress_store(k, o.compressed.data() + 2);
  o.reduced = reduce_add(x);
  o.reduced4 = reduce_add4(x, y, z, x * y);
  o.lt = less(x, y, k);
  o.le = less_equal(x, y, k);
  o.gt = greater(x, y);
  const I index = I::sequence(40);
  index.store(o.sequence.data());
  compress(k, index).store(o.compressed_index.data());
  o.unequal = not_equal(index, I::broadcast(43));
  (x / y).store(o.quotient.data());
  sqrt(max(x, D::zero() - x)).store(o.root.data());  // of |x|
  const std::uint32_t permutation[8] = {3, 0, 7, 1, 6, 2, 5, 4};
  const I loaded = I::load(k, permutation);
  loaded.store(o.index_loaded.data());
  plus(times(loaded, 3), 1).store(o.index_scaled.data());
  D::gather(k, a, I::load(all_lanes, permutation)).store(o.gathered.data());
  return o;
}

struct Inputs {
  double a[8], b[8], c[8];
  Mask k;
};

Inputs random_inputs(std::mt19937_64& random) {
  std::uniform_real_distribution<double> value(-2.0, 2.0);
  Inputs in;
  for (int l = 0; l < 8; ++l) {
    in.a[l] = value(random);
    // Some equal pairs, so that the comparisons meet ties.
    in.b[l] = l % 3 == 0 ? in.a[l] : value(random);
    in.c[l] = value(random);
  }
  in.k = Mask(random());
  return in;
}

// The portable lanes do what their comments say, checked lane by lane against scalar code.
TEST(Simd, PortableLanesDoWhatTheySay) {
  std::mt19937_64 random(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Inputs in = random_inputs(random);
    const Outcome o = apply_all<portable::Double8, portable::Index8>(in.a, in.b, in.c, in.k);
    double reduced = 0;
    int kept = 0;
    for (int l = 0; l < 8; ++l) {
      const bool on = (in.k >> l) & 1;
      EXPECT_EQ(o.loaded[l], on ? in.a[l] : 0.0);
      EXPECT_EQ(o.sum[l], in.a[l] + in.b[l]);
      EXPECT_EQ(o.maximum[l], std::max(in.a[l], in.b[l]));
      EXPECT_EQ(o.fused[l], std::fma(in.a[l], in.b[l], in.c[l]));
      EXPECT_EQ(o.fused_neg[l], std::fma(-in.a[l], in.b[l], in.c[l]));
      EXPECT_EQ(o.masked_fused[l], on ? std::fma(in.a[l], in.b[l], in.c[l]) : in.c[l]);
      EXPECT_EQ(o.selected[l], on ? in.a[l] : in.b[l]);
      EXPECT_EQ(o.stored[l + 2], on ? in.a[l] : -1.0);
      EXPECT_EQ(bool((o.lt >> l) & 1), on && in.a[l] < in.b[l]);
      EXPECT_EQ(bool((o.le >> l) & 1), on && in.a[l] <= in.b[l]);
      EXPECT_EQ(bool((o.gt >> l) & 1), in.a[l] > in.b[l]);
      EXPECT_EQ(o.sequence[l], 40u + l);
      EXPECT_EQ(o.quotient[l], in.a[l] / in.b[l]);
      EXPECT_EQ(o.root[l], std::sqrt(std::abs(in.a[l])));
      const std::uint32_t permutation[8] = {3, 0, 7, 1, 6, 2, 5, 4};
      EXPECT_EQ(o.index_loaded[l], on ? permutation[l] : 0u);
      EXPECT_EQ(o.index_scaled[l], (on ? permutation[l] : 0u) * 3 + 1);
      EXPECT_EQ(o.gathered[l], on ? in.a[permutation[l]] : 0.0);
      if (on) {
        EXPECT_EQ(o.compressed[2 + kept], in.a[l]);
        EXPECT_EQ(o.compressed_index[kept], 40u + l);
        ++kept;
      }
      reduced += in.a[l];
    }
    EXPECT_EQ(kept, lane_count(in.k));
    EXPECT_EQ(o.compressed[2 + kept], -1.0);  // nothing written past the kept lanes
    EXPECT_EQ(o.stored[0], -1.0);
    EXPECT_EQ(o.stored[10], -1.0);
    EXPECT_EQ(o.reduced, reduced);
    EXPECT_EQ(o.unequal, Mask(0xff & ~(1u << 3)));
  }
  EXPECT_EQ(first_lanes(0), 0);
  EXPECT_EQ(first_lanes(3), 0b111);
  EXPECT_EQ(first_lanes(8), 0xff);
  EXPECT_EQ(first_lanes(100), 0xff);
  EXPECT_EQ(without_lane(0xff, 2), 0xfb);
  EXPECT_EQ(without_lane(0xff, std::size_t(0) - 3), 0xff);  // an index below the batch
  EXPECT_EQ(without_lane(0xff, 8), 0xff);
}

// Every lane operation but the inverse square roots gives the same bits in both
// implementations (fused multiply-adds are fused in both), so a kernel written once behaves
// the same whichever is built, apart from the inverse distances.
TEST(Simd, BothImplementationsGiveTheSameBits) {
#if defined(SPHLAB_SIMD_HAVE_AVX512)
  std::mt19937_64 random(12);
  for (int trial = 0; trial < 200; ++trial) {
    const Inputs in = random_inputs(random);
    const Outcome p = apply_all<portable::Double8, portable::Index8>(in.a, in.b, in.c, in.k);
    const Outcome v = apply_all<avx512::Double8, avx512::Index8>(in.a, in.b, in.c, in.k);
    const auto same = [](const auto& x, const auto& y) {
      return std::memcmp(&x, &y, sizeof x) == 0;
    };
    EXPECT_TRUE(same(p.loaded, v.loaded) && same(p.sum, v.sum) &&
                same(p.difference, v.difference) && same(p.product, v.product) &&
                same(p.maximum, v.maximum))
        << trial;
    EXPECT_TRUE(same(p.fused, v.fused) && same(p.fused_neg, v.fused_neg) &&
                same(p.fused_sub, v.fused_sub) && same(p.masked_fused, v.masked_fused))
        << trial;
    EXPECT_TRUE(same(p.selected, v.selected) && same(p.zeroed, v.zeroed) &&
                same(p.stored, v.stored) && same(p.compressed, v.compressed))
        << trial;
    EXPECT_TRUE(same(p.reduced, v.reduced) && same(p.reduced4, v.reduced4)) << trial;
    EXPECT_TRUE(same(p.quotient, v.quotient) && same(p.root, v.root) &&
                same(p.gathered, v.gathered))
        << trial;
    EXPECT_TRUE(same(p.index_loaded, v.index_loaded) && same(p.index_scaled, v.index_scaled))
        << trial;
    EXPECT_EQ(p.lt, v.lt);
    EXPECT_EQ(p.le, v.le);
    EXPECT_EQ(p.gt, v.gt);
    EXPECT_EQ(p.unequal, v.unequal);
    EXPECT_TRUE(same(p.sequence, v.sequence));
    // Past the kept lanes the AVX-512 compress leaves zeros, as the portable one does.
    EXPECT_TRUE(same(p.compressed_index, v.compressed_index)) << trial;
  }
#else
  GTEST_SKIP() << "no AVX-512 lanes to compare with on this build";
#endif
}

// Sources and targets for the near-field sums: 29 sources (three full batches and a partial
// one) in a unit cube around the origin, read as cells of about 0.1 across for the multipole
// sums, whose targets lie 2 to 4 away.
struct NearField {
  std::vector<double> x, y, z, m, qxx, qxy, qxz, qyy, qyz, qzz;
  static constexpr std::size_t count = 29;

  explicit NearField(std::uint64_t seed) {
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> unit(-0.5, 0.5), mass(0.5, 1.5), moment(0.0, 1.0);
    for (std::size_t k = 0; k < count; ++k) {
      x.push_back(unit(random));
      y.push_back(unit(random));
      z.push_back(unit(random));
      m.push_back(mass(random));
      // A diagonally dominant (so positive) second moment, of a cell about 0.1 across.
      const double s2 = m.back() * 0.05 * 0.05;
      qxx.push_back(s2 * (1 + moment(random)));
      qyy.push_back(s2 * (1 + moment(random)));
      qzz.push_back(s2 * (1 + moment(random)));
      qxy.push_back(0.3 * s2 * (moment(random) - 0.5));
      qxz.push_back(0.3 * s2 * (moment(random) - 0.5));
      qyz.push_back(0.3 * s2 * (moment(random) - 0.5));
    }
  }
  // Sum over the sources but `skip` of m / r^2 and m / r (the magnitudes the errors scale with).
  std::array<double, 2> scale(const Vec3& p, double eps2, std::size_t skip = count) const {
    double force = 0, potential = 0;
    for (std::size_t k = 0; k < count; ++k) {
      if (k == skip) continue;
      const double r2 = (p - Vec3(x[k], y[k], z[k])).squaredNorm() + eps2;
      force += m[k] / r2;
      potential += m[k] / std::sqrt(r2);
    }
    return {force, potential};
  }
};

void expect_close(const gravity::PairSum& a, const gravity::PairSum& b, std::array<double, 2> scale,
                  double relative) {
  EXPECT_NEAR(a.ax, b.ax, relative * scale[0]);
  EXPECT_NEAR(a.ay, b.ay, relative * scale[0]);
  EXPECT_NEAR(a.az, b.az, relative * scale[0]);
  EXPECT_NEAR(a.phi, b.phi, relative * scale[1]);
}

// The near-field sums in their lane form, through the lanes D, against their loop form (what
// builds with the portable lanes run; direct_kernels.hpp). The loop form and the portable
// lanes take the inverse distance within 2 ulp of exact, so the differences are the AVX-512
// forms' errors carried through the powers of it that the terms hold, plus rounding in other
// places and orders in the sums (a few ulp of the magnitudes, far below the bounds):
//  - pairs, full form (4e-16): m/r^3 holds three powers, 1.2e-15; bound 1e-14 of sum m/r^2;
//  - cells, 6e-13 form: the quadrupole force terms hold i^7, 4.2e-12, and are at most a few
//    times 1e-2 of the monopole here; bound 5e-12 of sum m/r^2 (and of sum m/r);
//  - the FMM's mutual pairs, 6e-13 form: m/r^3 at 1.8e-12; bound 3e-12 of each side's magnitude.
template <class D>
void expect_lane_form_matches_loop_form() {
  namespace lane = gravity::lane_form;
  namespace loop = gravity::loop_form;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const NearField f(seed);
    const std::size_t n = NearField::count;
    const double eps2 = 1e-4;
    // Two of the sources as targets, the first skipping itself, the second skipping none.
    const Vec3 p(f.x[5], f.y[5], f.z[5]), p2(0.2, -0.1, 0.3);
    const double *x = f.x.data(), *y = f.y.data(), *z = f.z.data(), *m = f.m.data();
    const auto pairs = lane::gather_pairs<D>(x, y, z, m, n, 5, n, p, p2, eps2);
    const auto pairs_loop = loop::gather_pairs(x, y, z, m, n, 5, n, p, p2, eps2);
    expect_close(pairs.first, pairs_loop.first, f.scale(p, eps2, 5), 1e-14);
    expect_close(pairs.second, pairs_loop.second, f.scale(p2, eps2), 1e-14);

    const Vec3 far(2.0 + seed * 0.1, -1.0, 1.5), far2(-1.5, 2.5, -0.5 - seed * 0.1);
    const double *qxx = f.qxx.data(), *qxy = f.qxy.data(), *qxz = f.qxz.data();
    const double *qyy = f.qyy.data(), *qyz = f.qyz.data(), *qzz = f.qzz.data();
    for (const bool quadrupole : {false, true}) {
      const auto cells = lane::gather_cells<D>(x, y, z, m, qxx, qxy, qxz, qyy, qyz, qzz, n, far,
                                               far2, eps2, quadrupole);
      const auto cells_loop = loop::gather_cells(x, y, z, m, qxx, qxy, qxz, qyy, qyz, qzz, n, far,
                                                 far2, eps2, quadrupole);
      expect_close(cells.first, cells_loop.first, f.scale(far, eps2), 5e-12);
      expect_close(cells.second, cells_loop.second, f.scale(far2, eps2), 5e-12);
    }

    // Sources [0, 11) against [11, 29), both sides' sums from zero.
    std::array<std::vector<double>, 4> sums, sums_loop;
    for (auto& v : sums) v.assign(n, 0.0);
    for (auto& v : sums_loop) v.assign(n, 0.0);
    lane::mutual_pairs<D>(x, y, z, m, 0, 11, 11, n, eps2, sums[0].data(), sums[1].data(),
                          sums[2].data(), sums[3].data());
    loop::mutual_pairs(x, y, z, m, 0, 11, 11, n, eps2, sums_loop[0].data(), sums_loop[1].data(),
                       sums_loop[2].data(), sums_loop[3].data());
    for (std::size_t i = 0; i < n; ++i) {
      // Each side feels only the other range: all sources' magnitudes bound its sum.
      const std::array<double, 2> scale = f.scale(Vec3(x[i], y[i], z[i]), eps2, i);
      for (int q = 0; q < 4; ++q)
        EXPECT_NEAR(sums[q][i], sums_loop[q][i], 3e-12 * scale[q == 3 ? 1 : 0]) << i << " " << q;
    }
  }
}

TEST(Simd, NearFieldSumsAgreeAcrossForms) {
  expect_lane_form_matches_loop_form<portable::Double8>();
#if defined(SPHLAB_SIMD_HAVE_AVX512)
  expect_lane_form_matches_loop_form<avx512::Double8>();
#endif
}

}  // namespace
}  // namespace sphlab::simd
