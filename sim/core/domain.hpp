#pragma once

#include <algorithm>
#include <cmath>
#include <span>

#include "sim/core/simd.hpp"
#include "sim/core/vec.hpp"

namespace sphlab {

// Where the gas lives: open space (the default, where nothing wraps), or a periodic cuboid box
// [origin, origin + box) whose faces join the opposite faces (the scene's [domain] table).
struct Domain {
  bool periodic = false;
  Vec3 origin = Vec3::Zero();  // m, the box's lowest corner
  Vec3 box = Vec3::Zero();     // m, its sides; > 0 when periodic

  // The largest support radius at which the nearest image of a neighbour is the only one
  // within reach: any other image of a particle lies at least half a side away, and every
  // kernel vanishes at its support, so up to half the shortest side no pair is missed or
  // counted twice.
  double max_support() const { return 0.5 * box.minCoeff(); }
};

// The pair loops (neighbour search, density, forces) are templates on one of these two, the
// separation x_i - x_j they see; open space is the identity, so it costs nothing and keeps the
// bits of a loop written without it.
struct OpenSpace {
  double component(double d, int) const { return d; }
  simd::Double8 component(const simd::Double8& d, int) const { return d; }
  Vec3 separation(const Vec3& d) const { return d; }
  // The gap between two intervals on axis k (0 where they overlap).
  double gap(double a_min, double a_max, double b_min, double b_max, int) const {
    return std::max({0.0, b_min - a_max, a_min - b_max});
  }
};

// The minimum-image convention (Allen & Tildesley 1987, Computer Simulation of Liquids): each
// component of a separation shifted by a box side into [-L/2, L/2]. Positions are kept in the
// box (wrap_into below), so separations lie in (-L, L) up to round-off and one shift is enough.
// The shift is odd in d to the bit (d - L for d and -d + L = -(d - L) for -d round alike), so
// pair terms stay antisymmetric and momentum is conserved as in open space.
struct PeriodicBox {
  Vec3 side, half;

  explicit PeriodicBox(const Domain& domain) : side(domain.box), half(0.5 * domain.box) {}

  double component(double d, int k) const {
    if (d > half[k]) return d - side[k];
    if (d < -half[k]) return d + side[k];
    return d;
  }
  simd::Double8 component(const simd::Double8& d, int k) const {
    using D = simd::Double8;
    const D side_k = D::broadcast(side[k]);
    return select(greater(d, D::broadcast(half[k])), d - side_k,
                  select(less(d, D::broadcast(-half[k])), d + side_k, d));
  }
  Vec3 separation(const Vec3& d) const {
    return {component(d.x(), 0), component(d.y(), 1), component(d.z(), 2)};
  }
  // The smallest gap between interval a and the images of interval b one side either way: a
  // lower bound of the minimum-image distance on this axis of any point of a to any of b.
  double gap(double a_min, double a_max, double b_min, double b_max, int k) const {
    const OpenSpace open;
    const double shift = side[k];
    return std::min({open.gap(a_min, a_max, b_min, b_max, k),
                     open.gap(a_min, a_max, b_min + shift, b_max + shift, k),
                     open.gap(a_min, a_max, b_min - shift, b_max - shift, k)});
  }
};

// Calls f(OpenSpace{}) or f(PeriodicBox(domain)).
template <class F>
decltype(auto) with_boundary(const Domain& domain, F&& f) {
  if (domain.periodic) return f(PeriodicBox(domain));
  return f(OpenSpace{});
}

// x moved by whole sides into [lo, lo + side), or onto lo + side itself where the sum rounds
// there: within round-off of the box, which is all the minimum image needs. A coordinate inside
// keeps its bits; a non-finite one is left as it is, for the run's health check to find.
inline double wrapped_coordinate(double x, double lo, double side) {
  const double y = x - lo;
  if ((y >= 0 && y < side) || !std::isfinite(y)) return x;
  double inside = y - side * std::floor(y / side);
  if (!(inside >= 0 && inside < side)) inside = 0;  // floor's product rounded past a face
  return lo + inside;
}

// Every position moved into the periodic box; nothing in open space.
inline void wrap_into(const Domain& domain, std::span<Vec3> positions) {
  if (!domain.periodic) return;
  for (Vec3& x : positions)
    for (int k = 0; k < 3; ++k) x[k] = wrapped_coordinate(x[k], domain.origin[k], domain.box[k]);
}

}  // namespace sphlab
