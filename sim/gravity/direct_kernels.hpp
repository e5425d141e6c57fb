#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "sim/core/simd.hpp"
#include "sim/core/vec.hpp"

// The tree methods' near-field sums, in two forms selected by sim/core/simd.hpp's switch:
//   lane_form  eight sources at a time in simd's lanes, two targets per pass, the batch past
//              the end masked off: with AVX-512's lanes, what -march=native builds here run;
//   loop_form  one target at a time in plain loops that the compiler vectorises for whatever
//              the target machine has: with the portable lanes. The lane form through the
//              portable lanes is two to three times slower than these on AVX2 (the compiler
//              keeps the emulated lanes largely scalar), so the loops stay.
// The lane form takes the lane type as a template parameter, so that a test runs the same sums
// through both lane implementations and the loop form and compares them.
namespace sphlab::gravity {

// Sums of Plummer pair terms per unit G, for the tree methods' near fields.
struct PairSum {
  double ax = 0, ay = 0, az = 0, phi = 0;
};

// Sums for two target points at once.
struct TwoPairSums {
  PairSum first, second;
};

namespace lane_form {

// The eight lanes' partial sums added up, each in lane order; `sp` holds +m/r terms, the
// potential is their negative.
template <class D>
PairSum lane_sums(const D& sx, const D& sy, const D& sz, const D& sp) {
  return {reduce_add(sx), reduce_add(sy), reduce_add(sz), -reduce_add(sp)};
}

// The pull of sources [0, count) on the points p and p2, skipping for each the source at index
// `self` and `self2` (pass count or more to skip none); each load of a source serves both. The
// inverse distance to full double precision (simd's inverse_sqrt): these are the reference
// pair sums, which the tests compare with direct summation to 1e-13.
template <class D = simd::Double8>
inline TwoPairSums gather_pairs(const double* __restrict x, const double* __restrict y,
                                const double* __restrict z, const double* __restrict m,
                                std::size_t count, std::size_t self, std::size_t self2,
                                const Vec3& p, const Vec3& p2, double eps2) {
  const D soft = D::broadcast(eps2), one = D::broadcast(1.0), zero = D::zero();
  struct Target {
    D x, y, z, sx, sy, sz, sp;
    std::size_t self;
  };
  Target t[2] = {
      {D::broadcast(p.x()), D::broadcast(p.y()), D::broadcast(p.z()), zero, zero, zero, zero, self},
      {D::broadcast(p2.x()), D::broadcast(p2.y()), D::broadcast(p2.z()), zero, zero, zero, zero,
       self2}};
  for (std::size_t j = 0; j < count; j += 8) {
    const simd::Mask k = simd::first_lanes(count - j);
    const D xj = D::load(k, x + j), yj = D::load(k, y + j), zj = D::load(k, z + j),
            mj = D::load(k, m + j);
    for (Target& o : t) {
      // A branch, not a select: the compiler then splits the loop where j passes o.self and
      // drops the test from the iterations after it.
      simd::Mask ko = k;
      if (o.self >= j && o.self < j + 8) ko = simd::without_lane(k, o.self - j);
      const D dx = xj - o.x, dy = yj - o.y, dz = zj - o.z;
      const D mo = zero_unless(ko, mj);
      // Masked-off lanes get r^2 = 1: finite, and their mass is zero.
      const D r2 = select(ko, fma(dx, dx, fma(dy, dy, fma(dz, dz, soft))), one);
      const D inv = inverse_sqrt(r2);
      const D f = mo * (inv * (inv * inv));
      o.sx = fma(f, dx, o.sx);
      o.sy = fma(f, dy, o.sy);
      o.sz = fma(f, dz, o.sz);
      o.sp = fma(mo, inv, o.sp);
    }
  }
  return {lane_sums(t[0].sx, t[0].sy, t[0].sz, t[0].sp),
          lane_sums(t[1].sx, t[1].sy, t[1].sz, t[1].sp)};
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
template <class D = simd::Double8>
inline TwoPairSums gather_cells(const double* __restrict x, const double* __restrict y,
                                const double* __restrict z, const double* __restrict m,
                                const double* __restrict qxx, const double* __restrict qxy,
                                const double* __restrict qxz, const double* __restrict qyy,
                                const double* __restrict qyz, const double* __restrict qzz,
                                std::size_t count, const Vec3& p, const Vec3& p2, double eps2,
                                bool quadrupole) {
  const D half = D::broadcast(0.5), three_halves = D::broadcast(1.5);
  const D soft = D::broadcast(eps2), one = D::broadcast(1.0);
  const D three = D::broadcast(3.0), fifteen_halves = D::broadcast(7.5), zero = D::zero();
  struct Target {
    D x, y, z, sx, sy, sz, sp;
  };
  Target t[2] = {
      {D::broadcast(p.x()), D::broadcast(p.y()), D::broadcast(p.z()), zero, zero, zero, zero},
      {D::broadcast(p2.x()), D::broadcast(p2.y()), D::broadcast(p2.z()), zero, zero, zero, zero}};
  for (std::size_t j = 0; j < count; j += 8) {
    const simd::Mask k = simd::first_lanes(count - j);
    const D cx = D::load(k, x + j), cy = D::load(k, y + j), cz = D::load(k, z + j),
            mj = D::load(k, m + j);
    D q_xx = mj, q_xy = mj, q_xz = mj, q_yy = mj, q_yz = mj, q_zz = mj, trace = mj;
    if (quadrupole) {
      q_xx = D::load(k, qxx + j), q_xy = D::load(k, qxy + j), q_xz = D::load(k, qxz + j);
      q_yy = D::load(k, qyy + j), q_yz = D::load(k, qyz + j), q_zz = D::load(k, qzz + j);
      trace = q_xx + (q_yy + q_zz);
    }
    for (Target& o : t) {
      const D dx = o.x - cx, dy = o.y - cy, dz = o.z - cz;
      const D r2 = select(k, fma(dx, dx, fma(dy, dy, fma(dz, dz, soft))), one);
      const D inv = inverse_sqrt_6e13(r2);
      const D inv2 = inv * inv;
      const D inv3 = inv * inv2;
      if (!quadrupole) {
        const D f = mj * inv3;
        o.sx = fnma(f, dx, o.sx);
        o.sy = fnma(f, dy, o.sy);
        o.sz = fnma(f, dz, o.sz);
        o.sp = fma(mj, inv, o.sp);
        continue;
      }
      const D qx = fma(q_xx, dx, fma(q_xy, dy, q_xz * dz));
      const D qy = fma(q_xy, dx, fma(q_yy, dy, q_yz * dz));
      const D qz = fma(q_xz, dx, fma(q_yz, dy, q_zz * dz));
      const D xqx = fma(dx, qx, fma(dy, qy, dz * qz));
      // M - 1.5 i^2 tr + 7.5 i^4 xQx, and 3 i^2
      const D radial = fma(inv2, fnma(three_halves, trace, (fifteen_halves * inv2) * xqx), mj);
      const D tangential = three * inv2;
      o.sx = fnma(inv3, fms(radial, dx, tangential * qx), o.sx);
      o.sy = fnma(inv3, fms(radial, dy, tangential * qy), o.sy);
      o.sz = fnma(inv3, fms(radial, dz, tangential * qz), o.sz);
      // M + i^2 (1.5 i^2 xQx - 0.5 tr)
      const D level = fma(inv2, fnma(half, trace, (three_halves * inv2) * xqx), mj);
      o.sp = fma(inv, level, o.sp);
    }
  }
  return {lane_sums(t[0].sx, t[0].sy, t[0].sz, t[0].sp),
          lane_sums(t[1].sx, t[1].sy, t[1].sz, t[1].sp)};
}

// Direct Plummer pairs between particles [a0, a1) and [b0, b1) (disjoint), each pair once for
// both sides (per unit G): the FMM's near field. A pair's value is used with opposite signs, so
// momentum is conserved whatever the rounding, and the inverse distance is the 6e-13 form.
// Particles of A are taken two at a time, so that each load and store of B's coordinates and
// sums serves two pairs; put the longer range in B.
template <class D = simd::Double8>
void mutual_pairs(const double* __restrict x, const double* __restrict y,
                  const double* __restrict z, const double* __restrict m, std::size_t a0,
                  std::size_t a1, std::size_t b0, std::size_t b1, double eps2,
                  double* __restrict ax, double* __restrict ay, double* __restrict az,
                  double* __restrict phi) {
  const D soft = D::broadcast(eps2), zero = D::zero();
  const auto add_sums = [&](std::size_t i, const std::array<double, 4>& s) {
    ax[i] += s[0];
    ay[i] += s[1];
    az[i] += s[2];
    phi[i] -= s[3];
  };
  std::size_t i = a0;
  for (; i + 1 < a1; i += 2) {
    const D xi = D::broadcast(x[i]), yi = D::broadcast(y[i]), zi = D::broadcast(z[i]);
    const D xk = D::broadcast(x[i + 1]), yk = D::broadcast(y[i + 1]), zk = D::broadcast(z[i + 1]);
    const D mi = D::broadcast(m[i]), mk = D::broadcast(m[i + 1]);
    D sx = zero, sy = zero, sz = zero, sp = zero;
    D tx = zero, ty = zero, tz = zero, tp = zero;
    for (std::size_t j = b0; j < b1; j += 8) {
      const simd::Mask k = simd::first_lanes(b1 - j);
      const D xj = D::load(k, x + j), yj = D::load(k, y + j), zj = D::load(k, z + j),
              mj = D::load(k, m + j);
      const D dx = xj - xi, dy = yj - yi, dz = zj - zi;
      const D ex = xj - xk, ey = yj - yk, ez = zj - zk;
      const D inv = inverse_sqrt_6e13(fma(dx, dx, fma(dy, dy, fma(dz, dz, soft))));
      const D inw = inverse_sqrt_6e13(fma(ex, ex, fma(ey, ey, fma(ez, ez, soft))));
      const D inv3 = inv * (inv * inv), inw3 = inw * (inw * inw);
      const D fi = mj * inv3, fj = mi * inv3;
      const D gk = mj * inw3, gj = mk * inw3;
      sx = masked_fma(k, fi, dx, sx);
      sy = masked_fma(k, fi, dy, sy);
      sz = masked_fma(k, fi, dz, sz);
      sp = masked_fma(k, mj, inv, sp);
      tx = masked_fma(k, gk, ex, tx);
      ty = masked_fma(k, gk, ey, ty);
      tz = masked_fma(k, gk, ez, tz);
      tp = masked_fma(k, mj, inw, tp);
      const D bx = fma(fj, dx, gj * ex), by = fma(fj, dy, gj * ey), bz = fma(fj, dz, gj * ez);
      const D bp = fma(mi, inv, mk * inw);
      (D::load(k, ax + j) - bx).store(k, ax + j);
      (D::load(k, ay + j) - by).store(k, ay + j);
      (D::load(k, az + j) - bz).store(k, az + j);
      (D::load(k, phi + j) - bp).store(k, phi + j);
    }
    add_sums(i, reduce_add4(sx, sy, sz, sp));
    add_sums(i + 1, reduce_add4(tx, ty, tz, tp));
  }
  for (; i < a1; ++i) {
    const D xi = D::broadcast(x[i]), yi = D::broadcast(y[i]), zi = D::broadcast(z[i]);
    const D mi = D::broadcast(m[i]);
    D sx = zero, sy = zero, sz = zero, sp = zero;
    for (std::size_t j = b0; j < b1; j += 8) {
      const simd::Mask k = simd::first_lanes(b1 - j);
      const D dx = D::load(k, x + j) - xi, dy = D::load(k, y + j) - yi, dz = D::load(k, z + j) - zi;
      const D mj = D::load(k, m + j);
      const D inv = inverse_sqrt_6e13(fma(dx, dx, fma(dy, dy, fma(dz, dz, soft))));
      const D inv3 = inv * (inv * inv);
      const D fi = mj * inv3, fj = mi * inv3;
      sx = masked_fma(k, fi, dx, sx);
      sy = masked_fma(k, fi, dy, sy);
      sz = masked_fma(k, fi, dz, sz);
      sp = masked_fma(k, mj, inv, sp);
      fnma(fj, dx, D::load(k, ax + j)).store(k, ax + j);
      fnma(fj, dy, D::load(k, ay + j)).store(k, ay + j);
      fnma(fj, dz, D::load(k, az + j)).store(k, az + j);
      fnma(mi, inv, D::load(k, phi + j)).store(k, phi + j);
    }
    add_sums(i, reduce_add4(sx, sy, sz, sp));
  }
}

}  // namespace lane_form

namespace loop_form {

// The sums of lane_form::gather_pairs, per target point: a source's self term is kept finite
// (r^2 + 1) and weighted zero.
inline TwoPairSums gather_pairs(const double* __restrict x, const double* __restrict y,
                                const double* __restrict z, const double* __restrict m,
                                std::size_t count, std::size_t self, std::size_t self2,
                                const Vec3& p, const Vec3& p2, double eps2) {
  TwoPairSums out;
  PairSum* sums[2] = {&out.first, &out.second};
  const Vec3* points[2] = {&p, &p2};
  const std::size_t selves[2] = {self, self2};
  for (int o = 0; o < 2; ++o) {
    const double px = points[o]->x(), py = points[o]->y(), pz = points[o]->z();
    double ax = 0, ay = 0, az = 0, phi = 0;
#pragma omp simd reduction(+ : ax, ay, az, phi)
    for (std::size_t j = 0; j < count; ++j) {
      const double other = j == selves[o] ? 0.0 : 1.0;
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
}

// The sums of lane_form::gather_cells, per target point, term by term: g1 = -R^-3,
// g2 = 3 R^-5, g3 = -15 R^-7 as in multipoles.hpp.
inline TwoPairSums gather_cells(const double* __restrict x, const double* __restrict y,
                                const double* __restrict z, const double* __restrict m,
                                const double* __restrict qxx, const double* __restrict qxy,
                                const double* __restrict qxz, const double* __restrict qyy,
                                const double* __restrict qyz, const double* __restrict qzz,
                                std::size_t count, const Vec3& p, const Vec3& p2, double eps2,
                                bool quadrupole) {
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
}

// The pairs of lane_form::mutual_pairs, one particle of A at a time against all of B.
inline void mutual_pairs(const double* __restrict x, const double* __restrict y,
                         const double* __restrict z, const double* __restrict m, std::size_t a0,
                         std::size_t a1, std::size_t b0, std::size_t b1, double eps2,
                         double* __restrict ax, double* __restrict ay, double* __restrict az,
                         double* __restrict phi) {
  for (std::size_t i = a0; i < a1; ++i) {
    const double xi = x[i], yi = y[i], zi = z[i], mi = m[i];
    double sx = 0, sy = 0, sz = 0, sp = 0;
#pragma omp simd reduction(+ : sx, sy, sz, sp)
    for (std::size_t j = b0; j < b1; ++j) {
      const double dx = x[j] - xi, dy = y[j] - yi, dz = z[j] - zi;
      const double inv = 1.0 / std::sqrt(dx * dx + dy * dy + dz * dz + eps2);
      const double inv3 = inv * inv * inv;
      const double fi = m[j] * inv3, fj = mi * inv3;
      sx += fi * dx;
      sy += fi * dy;
      sz += fi * dz;
      sp += m[j] * inv;
      ax[j] -= fj * dx;
      ay[j] -= fj * dy;
      az[j] -= fj * dz;
      phi[j] -= mi * inv;
    }
    ax[i] += sx;
    ay[i] += sy;
    az[i] += sz;
    phi[i] -= sp;
  }
}

}  // namespace loop_form

#if defined(SPHLAB_SIMD_LANES_AVX512)
using lane_form::gather_cells;
using lane_form::gather_pairs;
using lane_form::mutual_pairs;
#else
using loop_form::gather_cells;
using loop_form::gather_pairs;
using loop_form::mutual_pairs;
#endif

}  // namespace sphlab::gravity
