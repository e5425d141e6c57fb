#include "sim/core/parallel.hpp"
#include "sim/gravity/multipoles.hpp"

#include <algorithm>
#include <cmath>

namespace sphlab::gravity {

namespace {

enum S2 { XX, XY, XZ, YY, YZ, ZZ };
enum S3 { XXX, XXY, XXZ, XYY, XYZ, XZZ, YYY, YYZ, YZZ, ZZZ };

Sym2 outer(const Vec3& v, double weight) {
  return {weight * v.x() * v.x(), weight * v.x() * v.y(), weight * v.x() * v.z(),
          weight * v.y() * v.y(), weight * v.y() * v.z(), weight * v.z() * v.z()};
}

// Largest distance from p to a corner of the box: bounds the distance to anything inside.
double farthest_corner(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  const Vec3 far = (p - lo).cwiseAbs().cwiseMax((hi - p).cwiseAbs());
  return far.norm();
}

}  // namespace

std::vector<CellMoments> compute_moments(const tree::Octree& tree, std::span<const Vec3> position,
                                         std::span<const double> mass) {
  std::vector<CellMoments> moments;
  compute_moments(tree, position, mass, moments);
  return moments;
}

void compute_moments(const tree::Octree& tree, std::span<const Vec3> position,
                     std::span<const double> mass, std::vector<CellMoments>& moments) {
  const auto& nodes = tree.nodes();
  moments.assign(nodes.size(), CellMoments{});
  const auto& leaves = tree.leaves();
  const auto leaf_count = static_cast<std::ptrdiff_t>(leaves.size());
#pragma omp parallel for schedule(static) if (static_cast<std::ptrdiff_t>(position.size()) > heavy_parallel_threshold)
  for (std::ptrdiff_t l = 0; l < leaf_count; ++l) {
    const auto& node = nodes[leaves[l]];
    CellMoments& m = moments[leaves[l]];
    Vec3 weighted = Vec3::Zero();
    for (auto i = node.begin; i < node.end; ++i) {
      m.mass += mass[i];
      weighted += mass[i] * position[i];
    }
    m.centre = m.mass > 0 ? Vec3(weighted / m.mass) : Vec3(0.5 * (node.box_min + node.box_max));
    for (auto i = node.begin; i < node.end; ++i) {
      const Vec3 d = position[i] - m.centre;
      const Sym2 q = outer(d, mass[i]);
      for (int k = 0; k < 6; ++k) m.quadrupole[k] += q[k];
      m.r_max = std::max(m.r_max, d.norm());
    }
  }
  // Parents after children: a reverse sweep of the breadth-first node order.
  for (std::size_t c = nodes.size(); c-- > 0;) {
    const auto& node = nodes[c];
    if (node.is_leaf()) continue;
    CellMoments& m = moments[c];
    Vec3 weighted = Vec3::Zero();
    for (int k = 0; k < node.child_count; ++k) {
      const CellMoments& child = moments[node.first_child + k];
      m.mass += child.mass;
      weighted += child.mass * child.centre;
    }
    m.centre = m.mass > 0 ? Vec3(weighted / m.mass) : Vec3(0.5 * (node.box_min + node.box_max));
    double reach = 0;
    for (int k = 0; k < node.child_count; ++k) {
      const CellMoments& child = moments[node.first_child + k];
      const Vec3 d = child.centre - m.centre;
      const Sym2 shift = outer(d, child.mass);  // parallel-axis theorem
      for (int j = 0; j < 6; ++j) m.quadrupole[j] += child.quadrupole[j] + shift[j];
      reach = std::max(reach, d.norm() + child.r_max);
    }
    m.r_max = std::min(reach, farthest_corner(m.centre, node.box_min, node.box_max));
  }
}

void LocalExpansion::add(const LocalExpansion& o) {
  c0 += o.c0;
  c1 += o.c1;
  for (int k = 0; k < 6; ++k) c2[k] += o.c2[k];
  for (int k = 0; k < 10; ++k) c3[k] += o.c3[k];
}

double LocalExpansion::potential(const Vec3& d) const {
  const double x = d.x(), y = d.y(), z = d.z();
  const double quadratic = c2[XX] * x * x + c2[YY] * y * y + c2[ZZ] * z * z +
                           2 * (c2[XY] * x * y + c2[XZ] * x * z + c2[YZ] * y * z);
  const double cubic = c3[XXX] * x * x * x + c3[YYY] * y * y * y + c3[ZZZ] * z * z * z +
                       3 * (c3[XXY] * x * x * y + c3[XXZ] * x * x * z + c3[XYY] * x * y * y +
                            c3[XZZ] * x * z * z + c3[YYZ] * y * y * z + c3[YZZ] * y * z * z) +
                       6 * c3[XYZ] * x * y * z;
  return c0 + c1.dot(d) + 0.5 * quadratic + cubic / 6.0;
}

Vec3 LocalExpansion::gradient(const Vec3& d) const {
  const double x = d.x(), y = d.y(), z = d.z();
  const double xx = x * x, yy = y * y, zz = z * z, xy = x * y, xz = x * z, yz = y * z;
  return {c1.x() + c2[XX] * x + c2[XY] * y + c2[XZ] * z +
              0.5 * (c3[XXX] * xx + c3[XYY] * yy + c3[XZZ] * zz) +
              c3[XXY] * xy + c3[XXZ] * xz + c3[XYZ] * yz,
          c1.y() + c2[XY] * x + c2[YY] * y + c2[YZ] * z +
              0.5 * (c3[XXY] * xx + c3[YYY] * yy + c3[YZZ] * zz) +
              c3[XYY] * xy + c3[XYZ] * xz + c3[YYZ] * yz,
          c1.z() + c2[XZ] * x + c2[YZ] * y + c2[ZZ] * z +
              0.5 * (c3[XXZ] * xx + c3[YYZ] * yy + c3[ZZZ] * zz) +
              c3[XYZ] * xy + c3[XZZ] * xz + c3[YZZ] * yz};
}

LocalExpansion LocalExpansion::shifted(const Vec3& s) const {
  LocalExpansion out;
  out.c0 = potential(s);
  out.c1 = gradient(s);
  const double x = s.x(), y = s.y(), z = s.z();
  out.c2[XX] = c2[XX] + c3[XXX] * x + c3[XXY] * y + c3[XXZ] * z;
  out.c2[XY] = c2[XY] + c3[XXY] * x + c3[XYY] * y + c3[XYZ] * z;
  out.c2[XZ] = c2[XZ] + c3[XXZ] * x + c3[XYZ] * y + c3[XZZ] * z;
  out.c2[YY] = c2[YY] + c3[XYY] * x + c3[YYY] * y + c3[YYZ] * z;
  out.c2[YZ] = c2[YZ] + c3[XYZ] * x + c3[YYZ] * y + c3[YZZ] * z;
  out.c2[ZZ] = c2[ZZ] + c3[XZZ] * x + c3[YZZ] * y + c3[ZZZ] * z;
  out.c3 = c3;
  return out;
}

void add_expansion_from_cell(LocalExpansion& e, const GreensDerivatives& d, double mass,
                             const Sym2& q) {
  const double x = d.x.x(), y = d.x.y(), z = d.x.z();
  const Vec3 qx = times(q, d.x);
  const double xqx = d.x.dot(qx), tr = trace(q);
  e.c0 -= mass * d.g0 + 0.5 * (d.g2 * xqx + d.g1 * tr);
  e.c1 -= mass * d.g1 * d.x + 0.5 * (d.g3 * xqx * d.x + d.g2 * (2.0 * qx + tr * d.x));
  const double m2 = -mass * d.g2, m1 = -mass * d.g1;
  auto& c2 = e.c2;
  c2[XX] += m2 * x * x + m1;
  c2[XY] += m2 * x * y;
  c2[XZ] += m2 * x * z;
  c2[YY] += m2 * y * y + m1;
  c2[YZ] += m2 * y * z;
  c2[ZZ] += m2 * z * z + m1;
  const double m3 = -mass * d.g3;
  auto& c3 = e.c3;
  c3[XXX] += m3 * x * x * x + 3 * m2 * x;
  c3[XXY] += m3 * x * x * y + m2 * y;
  c3[XXZ] += m3 * x * x * z + m2 * z;
  c3[XYY] += m3 * x * y * y + m2 * x;
  c3[XYZ] += m3 * x * y * z;
  c3[XZZ] += m3 * x * z * z + m2 * x;
  c3[YYY] += m3 * y * y * y + 3 * m2 * y;
  c3[YYZ] += m3 * y * y * z + m2 * z;
  c3[YZZ] += m3 * y * z * z + m2 * y;
  c3[ZZZ] += m3 * z * z * z + 3 * m2 * z;
}

Vec3 cell_acceleration(const GreensDerivatives& d, double mass, const Sym2* q) {
  Vec3 a = mass * d.g1 * d.x;  // = -grad Phi = M grad psi
  if (q != nullptr) {
    const Vec3 qx = times(*q, d.x);
    const double xqx = d.x.dot(qx);
    a += 0.5 * (d.g3 * xqx * d.x + d.g2 * (2.0 * qx + trace(*q) * d.x));
  }
  return a;
}

double cell_potential(const GreensDerivatives& d, double mass, const Sym2* q) {
  double phi = -mass * d.g0;
  if (q != nullptr) phi -= 0.5 * (d.g2 * d.x.dot(times(*q, d.x)) + d.g1 * trace(*q));
  return phi;
}

}  // namespace sphlab::gravity
