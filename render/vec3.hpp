// Three-vector arithmetic on the std::array<double, 3> that frame.hpp's cameras, markers and
// circles hold: written once here for the camera path, its projection and the overlays.
#pragma once

#include <array>
#include <cmath>

namespace sphlab::render {

using Vec3 = std::array<double, 3>;

inline Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }

inline Vec3 subtract(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

inline Vec3 scaled(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }

inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

inline double length(const Vec3& a) { return std::sqrt(dot(a, a)); }

inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// `a` divided by its length (each component divided, not multiplied by a reciprocal).
inline Vec3 normalised(const Vec3& a) {
  const double n = length(a);
  return {a[0] / n, a[1] / n, a[2] / n};
}

// A unit vector perpendicular to the unit vector `axis`: its cross product with whichever of x
// and y is further from parallel to it.
inline Vec3 perpendicular(const Vec3& axis) {
  const Vec3 helper = std::abs(axis[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 p = cross(axis, helper);
  return scaled(p, 1 / length(p));
}

}  // namespace sphlab::render
