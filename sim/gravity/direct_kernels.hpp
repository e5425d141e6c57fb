#pragma once

#include <cmath>
#include <cstddef>

#include "sim/core/vec.hpp"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace sphlab::gravity {

// Sums of Plummer pair terms per unit G, for the tree methods' near fields.
struct PairSum {
  double ax = 0, ay = 0, az = 0, phi = 0;
};

#if defined(__AVX512F__)
// 1 / sqrt(r2) in eight lanes: AVX-512's 14-bit estimate and two Newton steps,
// y <- y (3/2 - r2 y^2 / 2), to full double precision.
inline __m512d inverse_sqrt(__m512d r2) {
  const __m512d h = _mm512_mul_pd(_mm512_set1_pd(0.5), r2), three_halves = _mm512_set1_pd(1.5);
  __m512d y = _mm512_maskz_rsqrt14_pd(__mmask8(0xff), r2);
  y = _mm512_mul_pd(y, _mm512_fnmadd_pd(h, _mm512_mul_pd(y, y), three_halves));
  return _mm512_mul_pd(y, _mm512_fnmadd_pd(h, _mm512_mul_pd(y, y), three_halves));
}

// 1 / sqrt(r2) in eight lanes to a relative 6e-13 in five operations instead of seven: the
// 14-bit estimate y0 and one third-order step, y = y0 (1 + e/2 + 3e^2/8) with e = 1 - r2 y0^2
// (|e| < 1.3e-4, so the first omitted term, 5e^3/16, is below 6e-13). For the FMM's near field,
// whose force errors are 1e-3 and whose pair terms stay exactly antisymmetric whatever their
// rounding, and for Barnes-Hut's cell terms; direct summation, the reference, and Barnes-Hut's
// particle pairs keep the full-precision form above.
inline __m512d inverse_sqrt_6e13(__m512d r2) {
  const __m512d y = _mm512_maskz_rsqrt14_pd(__mmask8(0xff), r2);
  const __m512d e = _mm512_fnmadd_pd(r2, _mm512_mul_pd(y, y), _mm512_set1_pd(1.0));
  const __m512d series = _mm512_fmadd_pd(e, _mm512_set1_pd(0.375), _mm512_set1_pd(0.5));
  return _mm512_fmadd_pd(_mm512_mul_pd(y, e), series, y);
}

// The eight lanes' partial sums added up; `sp` holds +m/r terms, the potential is their negative.
inline PairSum lane_sums(__m512d sx, __m512d sy, __m512d sz, __m512d sp) {
  alignas(64) double lanes[4][8];
  _mm512_store_pd(lanes[0], sx);
  _mm512_store_pd(lanes[1], sy);
  _mm512_store_pd(lanes[2], sz);
  _mm512_store_pd(lanes[3], sp);
  PairSum s;
  for (int l = 0; l < 8; ++l) {
    s.ax += lanes[0][l];
    s.ay += lanes[1][l];
    s.az += lanes[2][l];
    s.phi -= lanes[3][l];
  }
  return s;
}
#endif

// Sums for two target points at once.
struct TwoPairSums {
  PairSum first, second;
};

// The pull of sources [0, count) on the points p and p2, skipping for each the source at index
// `self` and `self2` (pass count or more to skip none); each load of a source serves both. The
// inverse distance starts from AVX-512's rsqrt14 estimate (14 bits) and takes two Newton steps,
// y <- y (3/2 - r^2 y^2 / 2), to full double precision: far cheaper than a square root and a
// division. Without AVX-512 the compiler's vector square root and division are used.
inline TwoPairSums gather_pairs(const double* __restrict x, const double* __restrict y,
                                const double* __restrict z, const double* __restrict m,
                                std::size_t count, std::size_t self, std::size_t self2,
                                const Vec3& p, const Vec3& p2, double eps2) {
#if defined(__AVX512F__)
  const __m512d soft = _mm512_set1_pd(eps2), one = _mm512_set1_pd(1.0);
  struct Target {
    __m512d x, y, z, sx, sy, sz, sp;
    std::size_t self;
  };
  const __m512d zero = _mm512_setzero_pd();
  Target t[2] = {{_mm512_set1_pd(p.x()), _mm512_set1_pd(p.y()), _mm512_set1_pd(p.z()), zero, zero, zero, zero, self},
                 {_mm512_set1_pd(p2.x()), _mm512_set1_pd(p2.y()), _mm512_set1_pd(p2.z()), zero, zero, zero, zero, self2}};
  for (std::size_t j = 0; j < count; j += 8) {
    const __mmask8 k = count - j >= 8 ? __mmask8(0xff) : __mmask8((1u << (count - j)) - 1);
    const __m512d xj = _mm512_maskz_loadu_pd(k, x + j), yj = _mm512_maskz_loadu_pd(k, y + j);
    const __m512d zj = _mm512_maskz_loadu_pd(k, z + j), mj = _mm512_maskz_loadu_pd(k, m + j);
    for (Target& o : t) {
      __mmask8 ko = k;
      if (o.self >= j && o.self < j + 8) ko &= __mmask8(~(1u << (o.self - j)));
      const __m512d dx = _mm512_sub_pd(xj, o.x), dy = _mm512_sub_pd(yj, o.y), dz = _mm512_sub_pd(zj, o.z);
      const __m512d mo = _mm512_maskz_mov_pd(ko, mj);
      // Masked-off lanes get r^2 = 1: finite, and their mass is zero.
      const __m512d r2 = _mm512_mask_blend_pd(
          ko, one, _mm512_fmadd_pd(dx, dx, _mm512_fmadd_pd(dy, dy, _mm512_fmadd_pd(dz, dz, soft))));
      const __m512d inv = inverse_sqrt(r2);
      const __m512d f = _mm512_mul_pd(mo, _mm512_mul_pd(inv, _mm512_mul_pd(inv, inv)));
      o.sx = _mm512_fmadd_pd(f, dx, o.sx);
      o.sy = _mm512_fmadd_pd(f, dy, o.sy);
      o.sz = _mm512_fmadd_pd(f, dz, o.sz);
      o.sp = _mm512_fmadd_pd(mo, inv, o.sp);
    }
  }
  return {lane_sums(t[0].sx, t[0].sy, t[0].sz, t[0].sp), lane_sums(t[1].sx, t[1].sy, t[1].sz, t[1].sp)};
#else
  TwoPairSums out;
  PairSum* sums[2] = {&out.first, &out.second};
  const Vec3* points[2] = {&p, &p2};
  const std::size_t selves[2] = {self, self2};
  for (int o = 0; o < 2; ++o) {
    const double px = points[o]->x(), py = points[o]->y(), pz = points[o]->z();
    double ax = 0, ay = 0, az = 0, phi = 0;
#pragma omp simd reduction(+ : ax, ay, az, phi)
    for (std::size_t j = 0; j < count; ++j) {
      const double other = j == selves[o] ? 0.0 : 1.0;  // +1 keeps the unused self term finite
      const double dx = x[j] - px, dy = y[j] - py, dz = z[j] - pz;
      const double inv = 1.0 / std::sqrt(dx * dx + dy * dy + dz * dz + eps2 + (1.0 - other));
      const double f = other * m[j] * inv * inv * inv;
      ax += f * dx;
      ay += f * dy;
      az += f * dz;
      phi -= other * m[j] * inv;
    }
    *sums[o] = {ax, ay, az, phi};
  }
  return out;
#endif
}

// The pull of multipole sources [0, count) (centre x, y, z, mass m, second moments qxx..qzz)
// on the points p and p2 (the same list serves two particles, so each load serves both):
// monopole, plus quadrupole when asked; the formulas of cell_acceleration() and
// cell_potential() in multipoles.hpp, eight cells at a time, the inverse distance to 6e-13 (the
// multipole terms carry the method's 1e-4-level truncation error; with every cell opened, as
// theta -> 0, only the full-precision pair sums remain). With
// R^-1 = i, g1 = -i^3, g2 = 3 i^5 and g3 = -15 i^7 they factor as
//   a   = -i^3 [(M - 1.5 i^2 tr Q + 7.5 i^4 d.Qd) d - 3 i^2 Qd]
//   phi = -i   [M + i^2 (1.5 i^2 d.Qd - 0.5 tr Q)]      (d = p - centre),
// a fifth fewer operations than term by term.
inline TwoPairSums gather_cells(const double* __restrict x, const double* __restrict y,
                                const double* __restrict z, const double* __restrict m,
                                const double* __restrict qxx, const double* __restrict qxy,
                                const double* __restrict qxz, const double* __restrict qyy,
                                const double* __restrict qyz, const double* __restrict qzz,
                                std::size_t count, const Vec3& p, const Vec3& p2, double eps2,
                                bool quadrupole) {
#if defined(__AVX512F__)
  const __m512d half = _mm512_set1_pd(0.5), three_halves = _mm512_set1_pd(1.5);
  const __m512d soft = _mm512_set1_pd(eps2), one = _mm512_set1_pd(1.0);
  const __m512d three = _mm512_set1_pd(3.0), fifteen_halves = _mm512_set1_pd(7.5);
  struct Target {
    __m512d x, y, z, sx, sy, sz, sp;
  };
  Target t[2] = {{_mm512_set1_pd(p.x()), _mm512_set1_pd(p.y()), _mm512_set1_pd(p.z()),
                  _mm512_setzero_pd(), _mm512_setzero_pd(), _mm512_setzero_pd(), _mm512_setzero_pd()},
                 {_mm512_set1_pd(p2.x()), _mm512_set1_pd(p2.y()), _mm512_set1_pd(p2.z()),
                  _mm512_setzero_pd(), _mm512_setzero_pd(), _mm512_setzero_pd(), _mm512_setzero_pd()}};
  for (std::size_t j = 0; j < count; j += 8) {
    const __mmask8 k = count - j >= 8 ? __mmask8(0xff) : __mmask8((1u << (count - j)) - 1);
    const __m512d cx = _mm512_maskz_loadu_pd(k, x + j), cy = _mm512_maskz_loadu_pd(k, y + j);
    const __m512d cz = _mm512_maskz_loadu_pd(k, z + j), mj = _mm512_maskz_loadu_pd(k, m + j);
    __m512d q_xx = mj, q_xy = mj, q_xz = mj, q_yy = mj, q_yz = mj, q_zz = mj, trace = mj;
    if (quadrupole) {
      q_xx = _mm512_maskz_loadu_pd(k, qxx + j), q_xy = _mm512_maskz_loadu_pd(k, qxy + j);
      q_xz = _mm512_maskz_loadu_pd(k, qxz + j), q_yy = _mm512_maskz_loadu_pd(k, qyy + j);
      q_yz = _mm512_maskz_loadu_pd(k, qyz + j), q_zz = _mm512_maskz_loadu_pd(k, qzz + j);
      trace = _mm512_add_pd(q_xx, _mm512_add_pd(q_yy, q_zz));
    }
    for (Target& o : t) {
      const __m512d dx = _mm512_sub_pd(o.x, cx), dy = _mm512_sub_pd(o.y, cy), dz = _mm512_sub_pd(o.z, cz);
      const __m512d r2 = _mm512_mask_blend_pd(
          k, one, _mm512_fmadd_pd(dx, dx, _mm512_fmadd_pd(dy, dy, _mm512_fmadd_pd(dz, dz, soft))));
      const __m512d inv = inverse_sqrt_6e13(r2);
      const __m512d inv2 = _mm512_mul_pd(inv, inv);
      const __m512d inv3 = _mm512_mul_pd(inv, inv2);
      if (!quadrupole) {
        const __m512d f = _mm512_mul_pd(mj, inv3);
        o.sx = _mm512_fnmadd_pd(f, dx, o.sx);
        o.sy = _mm512_fnmadd_pd(f, dy, o.sy);
        o.sz = _mm512_fnmadd_pd(f, dz, o.sz);
        o.sp = _mm512_fmadd_pd(mj, inv, o.sp);
        continue;
      }
      const __m512d qx = _mm512_fmadd_pd(q_xx, dx, _mm512_fmadd_pd(q_xy, dy, _mm512_mul_pd(q_xz, dz)));
      const __m512d qy = _mm512_fmadd_pd(q_xy, dx, _mm512_fmadd_pd(q_yy, dy, _mm512_mul_pd(q_yz, dz)));
      const __m512d qz = _mm512_fmadd_pd(q_xz, dx, _mm512_fmadd_pd(q_yz, dy, _mm512_mul_pd(q_zz, dz)));
      const __m512d xqx = _mm512_fmadd_pd(dx, qx, _mm512_fmadd_pd(dy, qy, _mm512_mul_pd(dz, qz)));
      // M - 1.5 i^2 tr + 7.5 i^4 xQx, and 3 i^2
      const __m512d radial = _mm512_fmadd_pd(
          inv2, _mm512_fnmadd_pd(three_halves, trace, _mm512_mul_pd(_mm512_mul_pd(fifteen_halves, inv2), xqx)), mj);
      const __m512d tangential = _mm512_mul_pd(three, inv2);
      o.sx = _mm512_fnmadd_pd(inv3, _mm512_fmsub_pd(radial, dx, _mm512_mul_pd(tangential, qx)), o.sx);
      o.sy = _mm512_fnmadd_pd(inv3, _mm512_fmsub_pd(radial, dy, _mm512_mul_pd(tangential, qy)), o.sy);
      o.sz = _mm512_fnmadd_pd(inv3, _mm512_fmsub_pd(radial, dz, _mm512_mul_pd(tangential, qz)), o.sz);
      // M + i^2 (1.5 i^2 xQx - 0.5 tr)
      const __m512d level = _mm512_fmadd_pd(
          inv2, _mm512_fnmadd_pd(half, trace, _mm512_mul_pd(_mm512_mul_pd(three_halves, inv2), xqx)), mj);
      o.sp = _mm512_fmadd_pd(inv, level, o.sp);
    }
  }
  return {lane_sums(t[0].sx, t[0].sy, t[0].sz, t[0].sp), lane_sums(t[1].sx, t[1].sy, t[1].sz, t[1].sp)};
#else
  const double q_on = quadrupole ? 1.0 : 0.0;
  TwoPairSums out;
  PairSum* sums[2] = {&out.first, &out.second};
  const Vec3* points[2] = {&p, &p2};
  for (int o = 0; o < 2; ++o) {
    const double px = points[o]->x(), py = points[o]->y(), pz = points[o]->z();
    double ax = 0, ay = 0, az = 0, phi = 0;
#pragma omp simd reduction(+ : ax, ay, az, phi)
    for (std::size_t k = 0; k < count; ++k) {
      const double dx = px - x[k], dy = py - y[k], dz = pz - z[k];
      const double inv = 1.0 / std::sqrt(dx * dx + dy * dy + dz * dz + eps2);
      const double inv2 = inv * inv;
      const double g1 = -inv * inv2, g2 = -3.0 * g1 * inv2, g3 = -5.0 * g2 * inv2;
      const double qx = qxx[k] * dx + qxy[k] * dy + qxz[k] * dz;
      const double qy = qxy[k] * dx + qyy[k] * dy + qyz[k] * dz;
      const double qz = qxz[k] * dx + qyz[k] * dy + qzz[k] * dz;
      const double xqx = dx * qx + dy * qy + dz * qz;
      const double trace = qxx[k] + qyy[k] + qzz[k];
      const double radial = m[k] * g1 + q_on * 0.5 * (g3 * xqx + g2 * trace);
      ax += radial * dx + q_on * g2 * qx;
      ay += radial * dy + q_on * g2 * qy;
      az += radial * dz + q_on * g2 * qz;
      phi -= m[k] * inv + q_on * 0.5 * (g2 * xqx + g1 * trace);
    }
    *sums[o] = {ax, ay, az, phi};
  }
  return out;
#endif
}

}  // namespace sphlab::gravity
