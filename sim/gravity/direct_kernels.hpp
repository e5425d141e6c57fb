#pragma once

#include <cmath>
#include <cstddef>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace sphlab::gravity {

// Sums of Plummer pair terms per unit G, for the tree methods' near fields.
struct PairSum {
  double ax = 0, ay = 0, az = 0, phi = 0;
};

#if defined(__AVX512F__)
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

// The pull of sources [0, count) on the point p, skipping the source at index `self` (pass
// count or more to skip none). The inverse distance starts from AVX-512's rsqrt14 estimate
// (14 bits) and takes two Newton steps, y <- y (3/2 - r^2 y^2 / 2), to full double precision:
// far cheaper than a square root and a division. Without AVX-512 the compiler's vector square
// root and division are used.
inline PairSum gather_pairs(const double* __restrict x, const double* __restrict y,
                            const double* __restrict z, const double* __restrict m,
                            std::size_t count, std::size_t self, double px, double py, double pz,
                            double eps2) {
#if defined(__AVX512F__)
  const __m512d half = _mm512_set1_pd(0.5), three_halves = _mm512_set1_pd(1.5);
  const __m512d soft = _mm512_set1_pd(eps2), one = _mm512_set1_pd(1.0);
  const __m512d xi = _mm512_set1_pd(px), yi = _mm512_set1_pd(py), zi = _mm512_set1_pd(pz);
  __m512d sx = _mm512_setzero_pd(), sy = sx, sz = sx, sp = sx;
  for (std::size_t j = 0; j < count; j += 8) {
    __mmask8 k = count - j >= 8 ? __mmask8(0xff) : __mmask8((1u << (count - j)) - 1);
    if (self >= j && self < j + 8) k &= __mmask8(~(1u << (self - j)));
    const __m512d dx = _mm512_sub_pd(_mm512_maskz_loadu_pd(k, x + j), xi);
    const __m512d dy = _mm512_sub_pd(_mm512_maskz_loadu_pd(k, y + j), yi);
    const __m512d dz = _mm512_sub_pd(_mm512_maskz_loadu_pd(k, z + j), zi);
    const __m512d mj = _mm512_maskz_loadu_pd(k, m + j);
    // Masked-off lanes get r^2 = 1: finite, and their mass is zero.
    const __m512d r2 = _mm512_mask_blend_pd(
        k, one, _mm512_fmadd_pd(dx, dx, _mm512_fmadd_pd(dy, dy, _mm512_fmadd_pd(dz, dz, soft))));
    const __m512d h = _mm512_mul_pd(half, r2);
    __m512d inv = _mm512_maskz_rsqrt14_pd(__mmask8(0xff), r2);
    inv = _mm512_mul_pd(inv, _mm512_fnmadd_pd(h, _mm512_mul_pd(inv, inv), three_halves));
    inv = _mm512_mul_pd(inv, _mm512_fnmadd_pd(h, _mm512_mul_pd(inv, inv), three_halves));
    const __m512d f = _mm512_mul_pd(mj, _mm512_mul_pd(inv, _mm512_mul_pd(inv, inv)));
    sx = _mm512_fmadd_pd(f, dx, sx);
    sy = _mm512_fmadd_pd(f, dy, sy);
    sz = _mm512_fmadd_pd(f, dz, sz);
    sp = _mm512_fmadd_pd(mj, inv, sp);
  }
  return lane_sums(sx, sy, sz, sp);
#else
  double ax = 0, ay = 0, az = 0, phi = 0;
#pragma omp simd reduction(+ : ax, ay, az, phi)
  for (std::size_t j = 0; j < count; ++j) {
    const double other = j == self ? 0.0 : 1.0;  // +1 keeps the unused self term finite
    const double dx = x[j] - px, dy = y[j] - py, dz = z[j] - pz;
    const double inv = 1.0 / std::sqrt(dx * dx + dy * dy + dz * dz + eps2 + (1.0 - other));
    const double f = other * m[j] * inv * inv * inv;
    ax += f * dx;
    ay += f * dy;
    az += f * dz;
    phi -= other * m[j] * inv;
  }
  return {ax, ay, az, phi};
#endif
}

// The pull of multipole sources [0, count) (centre x, y, z, mass m, second moments qxx..qzz)
// on the point p: monopole, plus quadrupole when asked; the formulas of cell_acceleration() and
// cell_potential() in multipoles.hpp, eight cells at a time, inverse distance as above.
inline PairSum gather_cells(const double* __restrict x, const double* __restrict y,
                            const double* __restrict z, const double* __restrict m,
                            const double* __restrict qxx, const double* __restrict qxy,
                            const double* __restrict qxz, const double* __restrict qyy,
                            const double* __restrict qyz, const double* __restrict qzz,
                            std::size_t count, double px, double py, double pz, double eps2,
                            bool quadrupole) {
  const double q_on = quadrupole ? 1.0 : 0.0;
#if defined(__AVX512F__)
  const __m512d half = _mm512_set1_pd(0.5), three_halves = _mm512_set1_pd(1.5);
  const __m512d soft = _mm512_set1_pd(eps2), one = _mm512_set1_pd(1.0), qon = _mm512_set1_pd(q_on);
  const __m512d three = _mm512_set1_pd(3.0), five = _mm512_set1_pd(5.0);
  const __m512d xi = _mm512_set1_pd(px), yi = _mm512_set1_pd(py), zi = _mm512_set1_pd(pz);
  __m512d sx = _mm512_setzero_pd(), sy = sx, sz = sx, sp = sx;
  for (std::size_t j = 0; j < count; j += 8) {
    const __mmask8 k = count - j >= 8 ? __mmask8(0xff) : __mmask8((1u << (count - j)) - 1);
    const __m512d dx = _mm512_sub_pd(xi, _mm512_maskz_loadu_pd(k, x + j));
    const __m512d dy = _mm512_sub_pd(yi, _mm512_maskz_loadu_pd(k, y + j));
    const __m512d dz = _mm512_sub_pd(zi, _mm512_maskz_loadu_pd(k, z + j));
    const __m512d mj = _mm512_maskz_loadu_pd(k, m + j);
    const __m512d r2 = _mm512_mask_blend_pd(
        k, one, _mm512_fmadd_pd(dx, dx, _mm512_fmadd_pd(dy, dy, _mm512_fmadd_pd(dz, dz, soft))));
    const __m512d h = _mm512_mul_pd(half, r2);
    __m512d inv = _mm512_maskz_rsqrt14_pd(__mmask8(0xff), r2);
    inv = _mm512_mul_pd(inv, _mm512_fnmadd_pd(h, _mm512_mul_pd(inv, inv), three_halves));
    inv = _mm512_mul_pd(inv, _mm512_fnmadd_pd(h, _mm512_mul_pd(inv, inv), three_halves));
    const __m512d inv2 = _mm512_mul_pd(inv, inv);
    const __m512d g1 = _mm512_sub_pd(_mm512_setzero_pd(), _mm512_mul_pd(inv, inv2));  // -R^-3
    const __m512d g2 = _mm512_mul_pd(_mm512_mul_pd(three, inv2), _mm512_mul_pd(inv, inv2));
    const __m512d g3 = _mm512_sub_pd(_mm512_setzero_pd(), _mm512_mul_pd(five, _mm512_mul_pd(g2, inv2)));
    const __m512d q_xx = _mm512_maskz_loadu_pd(k, qxx + j), q_xy = _mm512_maskz_loadu_pd(k, qxy + j);
    const __m512d q_xz = _mm512_maskz_loadu_pd(k, qxz + j), q_yy = _mm512_maskz_loadu_pd(k, qyy + j);
    const __m512d q_yz = _mm512_maskz_loadu_pd(k, qyz + j), q_zz = _mm512_maskz_loadu_pd(k, qzz + j);
    const __m512d qx = _mm512_fmadd_pd(q_xx, dx, _mm512_fmadd_pd(q_xy, dy, _mm512_mul_pd(q_xz, dz)));
    const __m512d qy = _mm512_fmadd_pd(q_xy, dx, _mm512_fmadd_pd(q_yy, dy, _mm512_mul_pd(q_yz, dz)));
    const __m512d qz = _mm512_fmadd_pd(q_xz, dx, _mm512_fmadd_pd(q_yz, dy, _mm512_mul_pd(q_zz, dz)));
    const __m512d xqx = _mm512_fmadd_pd(dx, qx, _mm512_fmadd_pd(dy, qy, _mm512_mul_pd(dz, qz)));
    const __m512d trace = _mm512_add_pd(q_xx, _mm512_add_pd(q_yy, q_zz));
    // radial = M g1 + q (g3 xQx + g2 tr) / 2; a = radial d + q g2 Q d
    const __m512d radial = _mm512_fmadd_pd(
        mj, g1, _mm512_mul_pd(_mm512_mul_pd(qon, half), _mm512_fmadd_pd(g3, xqx, _mm512_mul_pd(g2, trace))));
    const __m512d tangential = _mm512_mul_pd(qon, g2);
    sx = _mm512_fmadd_pd(radial, dx, _mm512_fmadd_pd(tangential, qx, sx));
    sy = _mm512_fmadd_pd(radial, dy, _mm512_fmadd_pd(tangential, qy, sy));
    sz = _mm512_fmadd_pd(radial, dz, _mm512_fmadd_pd(tangential, qz, sz));
    // phi = -(M / R + q (g2 xQx + g1 tr) / 2)
    sp = _mm512_add_pd(sp, _mm512_fmadd_pd(
        mj, inv, _mm512_mul_pd(_mm512_mul_pd(qon, half), _mm512_fmadd_pd(g2, xqx, _mm512_mul_pd(g1, trace)))));
  }
  return lane_sums(sx, sy, sz, sp);
#else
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
  return {ax, ay, az, phi};
#endif
}

}  // namespace sphlab::gravity
