#pragma once

#include <array>
#include <cmath>
#include <span>
#include <vector>

#include "sim/core/simd.hpp"
#include "sim/core/vec.hpp"
#include "sim/tree/octree.hpp"

namespace sphlab::gravity {

// A symmetric 3x3 tensor stored as (xx, xy, xz, yy, yz, zz).
using Sym2 = std::array<double, 6>;
// A symmetric rank-3 tensor stored as
// (xxx, xxy, xxz, xyy, xyz, xzz, yyy, yyz, yzz, zzz).
using Sym3 = std::array<double, 10>;

inline double trace(const Sym2& q) { return q[0] + q[3] + q[5]; }

// q v for a symmetric q.
inline Vec3 times(const Sym2& q, const Vec3& v) {
  return {q[0] * v.x() + q[1] * v.y() + q[2] * v.z(), q[1] * v.x() + q[3] * v.y() + q[4] * v.z(),
          q[2] * v.x() + q[4] * v.y() + q[5] * v.z()};
}

// The moments of a cell about its centre of mass z: mass M, second moment
// Q_ij = sum m (x - z)_i (x - z)_j (not trace-free; the dipole vanishes about z), and r_max, the
// largest distance of one of its particles from z (Dehnen 2002's cell size for the MAC).
struct CellMoments {
  double mass = 0;
  Vec3 centre = Vec3::Zero();
  Sym2 quadrupole{};
  double r_max = 0;
};

// Moments of every cell, leaves from their particles and parents from their children (the
// parallel-axis theorem shifts a child's Q to the parent's centre). Arrays in tree order.
std::vector<CellMoments> compute_moments(const tree::Octree& tree, std::span<const Vec3> position,
                                         std::span<const double> mass);
// The same into `moments`, reusing its memory (a step's tree has about as many cells as the
// last one's).
void compute_moments(const tree::Octree& tree, std::span<const Vec3> position,
                     std::span<const double> mass, std::vector<CellMoments>& moments);

// Derivatives of the Plummer-softened Green's function psi(x) = (|x|^2 + eps^2)^(-1/2), the
// potential of thesis eq. (41) per unit G m. With R^2 = |x|^2 + eps^2 and
// g1 = -R^-3, g2 = 3 R^-5, g3 = -15 R^-7:
//   d_i psi     = g1 x_i
//   d_ij psi    = g2 x_i x_j + g1 delta_ij
//   d_ijk psi   = g3 x_i x_j x_k + g2 (delta_ij x_k + delta_ik x_j + delta_jk x_i)
// Exact derivatives (R depends on x through |x|^2 only), so the expansions below are Taylor
// series of the softened potential itself.
struct GreensDerivatives {
  double g0, g1, g2, g3;
  Vec3 x;
};

// The inverse distance from simd's scalar inverse_sqrt: to double precision in a fraction of the
// latency of a square root and a division, which the tree walks wait on.
inline GreensDerivatives greens_derivatives(const Vec3& x, double eps2) {
  const double r2 = x.squaredNorm() + eps2;
  const double inv = simd::inverse_sqrt(r2);
  const double inv2 = inv * inv;
  const double g1 = -inv * inv2;
  return {inv, g1, -3.0 * g1 * inv2, -5.0 * (-3.0 * g1 * inv2) * inv2, x};
}

// Taylor coefficients of the potential about a cell's centre, up to third order:
//   Phi(z + d) = c0 + c1.d + (1/2) d.c2.d + (1/6) c3:ddd.
struct LocalExpansion {
  double c0 = 0;
  Vec3 c1 = Vec3::Zero();
  Sym2 c2{};
  Sym3 c3{};

  void add(const LocalExpansion& other);
  // The same polynomial about z + s (exact for a cubic).
  LocalExpansion shifted(const Vec3& s) const;
  // Phi and grad Phi at z + d.
  double potential(const Vec3& d) const;
  Vec3 gradient(const Vec3& d) const;
};

// The expansion of order p = 3 (total order n + m <= 3 in the Taylor order n at the target and
// the multipole order m of the source, Dehnen 2002 §2) that a source cell of mass M and second
// moment Q produces about a target at separation x = z_target - z_source, per unit G:
//   c0 = -(M psi + (1/2) Q:d2psi),  c1 = -(M d psi + (1/2) Q:d3psi),
//   c2 = -M d2psi,                  c3 = -M d3psi.
// Keeping exactly the terms with n + m <= 3 on both sides makes the force on every cell from
// every other equal and opposite, so momentum is conserved to round-off.
// Added in place to `target` (the walk's hot path: no temporary).
void add_expansion_from_cell(LocalExpansion& target, const GreensDerivatives& d, double mass,
                             const Sym2& q);

// Both directions of one cell-cell interaction at once: `a` receives the expansion of source b
// and `b` that of source a, with d the Green's function derivatives at x = z_a - z_b. The same
// as two add_expansion_from_cell() calls (the second with x -> -x), but the second- and
// third-order tensors, which differ between the two sides only by the source mass and, at odd
// order, the sign, are formed once.
inline void add_mutual_expansions(LocalExpansion& a, LocalExpansion& b, const GreensDerivatives& d,
                                  double mass_a, const Sym2& q_a, double mass_b, const Sym2& q_b) {
  const double x = d.x.x(), y = d.x.y(), z = d.x.z();
  // Orders 0 and 1 carry the sources' quadrupoles: one side each.
  const auto low_orders = [&](LocalExpansion& e, double mass, const Sym2& q, double sign) {
    const Vec3 qx = times(q, d.x);
    const double xqx = d.x.dot(qx), tr = trace(q);
    e.c0 -= mass * d.g0 + 0.5 * (d.g2 * xqx + d.g1 * tr);
    e.c1 -= sign * (mass * d.g1 * d.x + 0.5 * (d.g3 * xqx * d.x + d.g2 * (2.0 * qx + tr * d.x)));
  };
  low_orders(a, mass_b, q_b, 1.0);
  low_orders(b, mass_a, q_a, -1.0);
  // Orders 2 and 3 per unit source mass: -d2psi and -d3psi at x (d3psi is odd in x).
  const double g2 = d.g2, g1 = d.g1, g3 = d.g3;
  const double t2[6] = {-(g2 * x * x + g1), -g2 * x * y, -g2 * x * z,
                        -(g2 * y * y + g1), -g2 * y * z, -(g2 * z * z + g1)};
  const double t3[10] = {-(g3 * x * x * x + 3 * g2 * x), -(g3 * x * x * y + g2 * y),
                         -(g3 * x * x * z + g2 * z),     -(g3 * x * y * y + g2 * x),
                         -g3 * x * y * z,                -(g3 * x * z * z + g2 * x),
                         -(g3 * y * y * y + 3 * g2 * y), -(g3 * y * y * z + g2 * z),
                         -(g3 * y * z * z + g2 * y),     -(g3 * z * z * z + 3 * g2 * z)};
  for (int k = 0; k < 6; ++k) {
    a.c2[k] += mass_b * t2[k];
    b.c2[k] += mass_a * t2[k];
  }
  for (int k = 0; k < 10; ++k) {
    a.c3[k] += mass_b * t3[k];
    b.c3[k] -= mass_a * t3[k];
  }
}

// Acceleration (per unit G) a particle at separation x from a cell's centre feels: monopole,
// plus the quadrupole term -(1/2) Q:d3psi when asked (Barnes-Hut).
Vec3 cell_acceleration(const GreensDerivatives& d, double mass, const Sym2* q);
double cell_potential(const GreensDerivatives& d, double mass, const Sym2* q);

}  // namespace sphlab::gravity
