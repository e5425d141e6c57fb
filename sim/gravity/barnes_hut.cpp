#include "sim/gravity/barnes_hut.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/core/parallel.hpp"
#include "sim/gravity/direct_kernels.hpp"

namespace sphlab::gravity {

namespace {

// One leaf's interaction list: the cells used whole (their moments copied into separate arrays,
// so the sum over them vectorises) and the particle ranges summed directly.
struct InteractionList {
  std::vector<double> x, y, z, m, qxx, qxy, qxz, qyy, qyz, qzz;
  // The particles of the opened leaves, copied next to each other for one long direct loop.
  std::vector<double> px, py, pz, pm;
  std::size_t own_offset = 0;  // where the walking leaf's own particles start in that copy

  void clear() {
    for (auto* v : {&x, &y, &z, &m, &qxx, &qxy, &qxz, &qyy, &qyz, &qzz, &px, &py, &pz, &pm}) v->clear();
  }
  void add_particles(const double* xs, const double* ys, const double* zs, const double* ms,
                     std::uint32_t begin, std::uint32_t end) {
    px.insert(px.end(), xs + begin, xs + end);
    py.insert(py.end(), ys + begin, ys + end);
    pz.insert(pz.end(), zs + begin, zs + end);
    pm.insert(pm.end(), ms + begin, ms + end);
  }
  void add_cell(const CellMoments& c) {
    x.push_back(c.centre.x());
    y.push_back(c.centre.y());
    z.push_back(c.centre.z());
    m.push_back(c.mass);
    qxx.push_back(c.quadrupole[0]);
    qxy.push_back(c.quadrupole[1]);
    qxz.push_back(c.quadrupole[2]);
    qyy.push_back(c.quadrupole[3]);
    qyz.push_back(c.quadrupole[4]);
    qzz.push_back(c.quadrupole[5]);
  }
};

}  // namespace

GravityStats barnes_hut_gravity(const tree::Octree& tree, std::span<const CellMoments> moments,
                                std::span<const Vec3> position, std::span<const double> mass,
                                const BarnesHutSettings& settings, double softening, double G,
                                std::span<Vec3> acceleration, std::span<double> potential,
                                const ActiveSet* targets) {
  const auto& nodes = tree.nodes();
  const std::size_t n = position.size();
  const double eps2 = softening * softening;
  // Per cell, the distance beyond which it may be used whole: s / theta + delta, with s the
  // side of the cell's particles' box (tighter than its octree cube, never smaller than the
  // spread of its mass in any direction).
  std::vector<double> opening(nodes.size());
  for (std::size_t c = 0; c < nodes.size(); ++c) {
    const Vec3 box_centre = 0.5 * (nodes[c].box_min + nodes[c].box_max);
    const double side = (nodes[c].box_max - nodes[c].box_min).maxCoeff();
    opening[c] = side / settings.theta + (moments[c].centre - box_centre).norm();
  }
  std::vector<double> xs(n), ys(n), zs(n);
  for (std::size_t i = 0; i < n; ++i) {
    xs[i] = position[i].x();
    ys[i] = position[i].y();
    zs[i] = position[i].z();
  }
  // Groups: runs of at most group_size consecutive (Morton-ordered) particles of one leaf, so
  // their boxes are compact and the shared walk is barely more cautious than per particle.
  struct Group {
    std::uint32_t leaf, begin, end;
  };
  const auto is_target = [&](std::uint32_t i) { return !targets || targets->contains(i); };
  std::vector<Group> groups;
  for (const std::uint32_t leaf : tree.leaves())
    for (auto b = nodes[leaf].begin; b < nodes[leaf].end; b += settings.group_size) {
      const Group group{leaf, b, std::min(nodes[leaf].end, b + settings.group_size)};
      bool any = false;  // groups without a target need no walk
      for (auto i = group.begin; i < group.end && !any; ++i) any = is_target(i);
      if (any) groups.push_back(group);
    }
  const auto group_count = static_cast<std::ptrdiff_t>(groups.size());
  double interactions = 0, cell_terms_total = 0, pair_terms_total = 0;
#pragma omp parallel reduction(+ : interactions, cell_terms_total, pair_terms_total) if (static_cast<std::ptrdiff_t>(n) > heavy_parallel_threshold)
  {
    std::vector<std::uint32_t> stack;
    InteractionList list;
#pragma omp for schedule(dynamic, 32)
    for (std::ptrdiff_t g = 0; g < group_count; ++g) {
      const Group group = groups[g];
      Vec3 lo = position[group.begin], hi = lo;
      for (auto i = group.begin + 1; i < group.end; ++i) {
        lo = lo.cwiseMin(position[i]);
        hi = hi.cwiseMax(position[i]);
      }
      // One walk for the group: a cell is used whole only if it passes the criterion from every
      // point of the group's box, which makes it at least as safe for each particle.
      list.clear();
      stack.assign(1, 0);
      while (!stack.empty()) {
        const std::uint32_t c = stack.back();
        stack.pop_back();
        const auto& node = nodes[c];
        const double d2 = tree::point_box_distance2(moments[c].centre, lo, hi);
        if (d2 > opening[c] * opening[c]) {
          list.add_cell(moments[c]);
        } else if (node.is_leaf()) {
          if (c == group.leaf) list.own_offset = list.pm.size() + (group.begin - node.begin);
          list.add_particles(xs.data(), ys.data(), zs.data(), mass.data(), node.begin, node.end);
        } else {
          for (int k = 0; k < node.child_count; ++k) stack.push_back(node.first_child + k);
        }
      }
      double members = 0;
      for (auto i = group.begin; i < group.end; ++i) {
        if (!is_target(i)) continue;
        ++members;
        const PairSum far = gather_cells(list.x.data(), list.y.data(), list.z.data(), list.m.data(),
                                         list.qxx.data(), list.qxy.data(), list.qxz.data(),
                                         list.qyy.data(), list.qyz.data(), list.qzz.data(),
                                         list.m.size(), xs[i], ys[i], zs[i], eps2,
                                         settings.quadrupole);
        const PairSum near =
            gather_pairs(list.px.data(), list.py.data(), list.pz.data(), list.pm.data(),
                         list.pm.size(), list.own_offset + (i - group.begin), xs[i], ys[i], zs[i], eps2);
        acceleration[i] += G * Vec3(far.ax + near.ax, far.ay + near.ay, far.az + near.az);
        potential[i] = G * (far.phi + near.phi);
      }
      cell_terms_total += members * list.m.size();
      pair_terms_total += members * (list.pm.size() - 1);
      interactions += members * (list.m.size() + list.pm.size() - 1);
    }
  }
  const auto evaluated = static_cast<double>(targets ? targets->size() : n);
  return {evaluated == 0 ? 0.0 : interactions / evaluated, cell_terms_total, pair_terms_total};
}

}  // namespace sphlab::gravity
