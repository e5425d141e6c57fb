#include "sim/gravity/barnes_hut.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/core/parallel.hpp"
#include "sim/core/simd.hpp"
#include "sim/gravity/direct_kernels.hpp"

namespace sphlab::gravity {

namespace {

// The cells as the walk reads them, one array per quantity, so that the criterion is tested
// for all children of an opened cell at once (they are stored next to each other) and the used
// ones are copied to the list in one compressing store per quantity.
struct CellTable {
  std::vector<double> x, y, z, opening2, m, qxx, qxy, qxz, qyy, qyz, qzz;
  std::vector<std::int32_t> first_child;  // -1: a leaf
  std::vector<std::uint32_t> child_count, begin, end;

  void resize(std::size_t count) {
    for (auto* v : {&x, &y, &z, &opening2, &m, &qxx, &qxy, &qxz, &qyy, &qyz, &qzz}) v->resize(count);
    first_child.resize(count);
    child_count.resize(count);
    begin.resize(count);
    end.resize(count);
  }
};

// One group's interaction list: the cells used whole (their moments in separate arrays, so the
// sum over them vectorises) and the particles of the opened leaves, copied next to each other
// for one long direct loop. `cells` and `particles` count the used part; the arrays only grow,
// and always hold at least eight spare cells, so that a whole sibling set can be stored.
struct InteractionList {
  std::vector<double> x, y, z, m, qxx, qxy, qxz, qyy, qyz, qzz;
  std::vector<double> px, py, pz, pm;
  std::size_t cells = 0, particles = 0;
  std::size_t own_offset = 0;  // where the walking group's own particles start in that copy

  void clear() { cells = particles = 0; }
  void make_room_for_cells(std::size_t more) {
    if (cells + more <= x.size()) return;
    for (auto* v : {&x, &y, &z, &m, &qxx, &qxy, &qxz, &qyy, &qyz, &qzz})
      v->resize(std::max<std::size_t>(64, 2 * (cells + more)));
  }
  void add_cell(const CellTable& t, std::uint32_t c) {
    make_room_for_cells(1);
    x[cells] = t.x[c];
    y[cells] = t.y[c];
    z[cells] = t.z[c];
    m[cells] = t.m[c];
    qxx[cells] = t.qxx[c];
    qxy[cells] = t.qxy[c];
    qxz[cells] = t.qxz[c];
    qyy[cells] = t.qyy[c];
    qyz[cells] = t.qyz[c];
    qzz[cells] = t.qzz[c];
    ++cells;
  }
  void add_particles(const double* xs, const double* ys, const double* zs, const double* ms,
                     std::uint32_t begin, std::uint32_t end) {
    const std::size_t count = end - begin;
    if (particles + count > px.size())
      for (auto* v : {&px, &py, &pz, &pm}) v->resize(std::max<std::size_t>(256, 2 * (particles + count)));
    // Leaves are short: eight at a time in line, not four library calls per leaf.
    for (std::size_t j = 0; j < count; j += 8) {
      const simd::Mask k = simd::first_lanes(count - j);
      const auto copy = [&](const double* from, std::vector<double>& to) {
        simd::Double8::load(k, from + begin + j).store(k, to.data() + particles + j);
      };
      copy(xs, px);
      copy(ys, py);
      copy(zs, pz);
      copy(ms, pm);
    }
    particles += count;
  }
};

// Which of the `count` <= 8 cells from `first` (the children of one cell) pass the criterion
// seen from the box [lo, hi]: bit k for cell first + k. In eight lanes with AVX-512; a loop over
// the children with the portable lanes, which through them took a fifth longer on AVX2 (the
// masked loads and the mask are emulated lane by lane).
std::uint32_t usable_cells(const CellTable& t, std::uint32_t first, std::uint32_t count,
                           const Vec3& lo, const Vec3& hi) {
#if defined(SPHLAB_SIMD_LANES_AVX512)
  using D = simd::Double8;
  const simd::Mask k = simd::first_lanes(count);
  const auto gap2 = [&](const std::vector<double>& c, int axis) {
    const D v = D::load(k, c.data() + first);
    const D g = max(max(D::broadcast(lo[axis]) - v, v - D::broadcast(hi[axis])), D::zero());
    return g * g;
  };
  const D d2 = (gap2(t.x, 0) + gap2(t.y, 1)) + gap2(t.z, 2);
  return greater(d2, D::load(k, t.opening2.data() + first), k);
#else
  std::uint32_t bits = 0;
  for (std::uint32_t j = 0; j < count; ++j) {
    const Vec3 c(t.x[first + j], t.y[first + j], t.z[first + j]);
    if (tree::point_box_distance2(c, lo, hi) > t.opening2[first + j]) bits |= 1u << j;
  }
  return bits;
#endif
}

// Appends the cells first + k for the set bits k of `use` to the list: with AVX-512 one
// compressing store per quantity, with the portable lanes cell by cell (as usable_cells).
void add_cells(const CellTable& t, std::uint32_t first, std::uint32_t use, InteractionList& list) {
#if defined(SPHLAB_SIMD_LANES_AVX512)
  list.make_room_for_cells(8);
  const auto k = static_cast<simd::Mask>(use);
  const auto copy = [&](const std::vector<double>& from, std::vector<double>& to) {
    simd::Double8::load(k, from.data() + first).compress_store(k, to.data() + list.cells);
  };
  copy(t.x, list.x);
  copy(t.y, list.y);
  copy(t.z, list.z);
  copy(t.m, list.m);
  copy(t.qxx, list.qxx);
  copy(t.qxy, list.qxy);
  copy(t.qxz, list.qxz);
  copy(t.qyy, list.qyy);
  copy(t.qyz, list.qyz);
  copy(t.qzz, list.qzz);
  list.cells += static_cast<std::size_t>(simd::lane_count(k));
#else
  for (std::uint32_t j = 0; use != 0; ++j, use >>= 1)
    if (use & 1u) list.add_cell(t, first + j);
#endif
}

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
  CellTable cells;
  cells.resize(nodes.size());
  const auto cell_count = static_cast<std::ptrdiff_t>(nodes.size());
#pragma omp parallel for schedule(static) if (cell_count > parallel_threshold)
  for (std::ptrdiff_t c = 0; c < cell_count; ++c) {
    const auto& node = nodes[c];
    const CellMoments& mc = moments[c];
    const Vec3 box_centre = 0.5 * (node.box_min + node.box_max);
    const double side = (node.box_max - node.box_min).maxCoeff();
    const double opening = side / settings.theta + (mc.centre - box_centre).norm();
    cells.x[c] = mc.centre.x();
    cells.y[c] = mc.centre.y();
    cells.z[c] = mc.centre.z();
    cells.opening2[c] = opening * opening;
    cells.m[c] = mc.mass;
    const Sym2& q = mc.quadrupole;
    cells.qxx[c] = q[0];
    cells.qxy[c] = q[1];
    cells.qxz[c] = q[2];
    cells.qyy[c] = q[3];
    cells.qyz[c] = q[4];
    cells.qzz[c] = q[5];
    cells.first_child[c] = node.first_child;
    cells.child_count[c] = node.child_count;
    cells.begin[c] = node.begin;
    cells.end[c] = node.end;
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
    std::vector<std::uint32_t> stack, members;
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
      stack.clear();
      // The stack holds opened cells, whose children are still to be tested.
      const auto open = [&](std::uint32_t c) {
        if (cells.first_child[c] >= 0) {
          stack.push_back(c);
          return;
        }
        if (c == group.leaf) list.own_offset = list.particles + (group.begin - cells.begin[c]);
        list.add_particles(xs.data(), ys.data(), zs.data(), mass.data(), cells.begin[c], cells.end[c]);
      };
      if (usable_cells(cells, 0, 1, lo, hi) != 0)
        add_cells(cells, 0, 1, list);
      else
        open(0);
      while (!stack.empty()) {
        const std::uint32_t parent = stack.back();
        stack.pop_back();
        const auto first = static_cast<std::uint32_t>(cells.first_child[parent]);
        const std::uint32_t count = cells.child_count[parent];
        const std::uint32_t use = usable_cells(cells, first, count, lo, hi);
        if (use != 0) add_cells(cells, first, use, list);
        for (std::uint32_t rest = ~use & ((1u << count) - 1); rest != 0; rest &= rest - 1)
          open(first + static_cast<std::uint32_t>(__builtin_ctz(rest)));
      }
      // The group's targets, two at a time through both lists (an odd one out is paired
      // with itself and written once).
      members.clear();
      for (auto i = group.begin; i < group.end; ++i)
        if (is_target(i)) members.push_back(i);
      const auto member_count = static_cast<std::uint32_t>(members.size());
      for (std::uint32_t k = 0; k < member_count; k += 2) {
        const std::uint32_t pair[2] = {members[k], members[std::min(k + 1, member_count - 1)]};
        const TwoPairSums far = gather_cells(
            list.x.data(), list.y.data(), list.z.data(), list.m.data(), list.qxx.data(),
            list.qxy.data(), list.qxz.data(), list.qyy.data(), list.qyz.data(), list.qzz.data(),
            list.cells, position[pair[0]], position[pair[1]], eps2, settings.quadrupole);
        const TwoPairSums near = gather_pairs(
            list.px.data(), list.py.data(), list.pz.data(), list.pm.data(), list.particles,
            list.own_offset + (pair[0] - group.begin), list.own_offset + (pair[1] - group.begin),
            position[pair[0]], position[pair[1]], eps2);
        const PairSum* far_of[2] = {&far.first, &far.second};
        const PairSum* near_of[2] = {&near.first, &near.second};
        for (std::uint32_t o = 0; o < std::min(2u, member_count - k); ++o) {
          const std::uint32_t i = pair[o];
          const PairSum& f = *far_of[o];
          const PairSum& d = *near_of[o];
          acceleration[i] += G * Vec3(f.ax + d.ax, f.ay + d.ay, f.az + d.az);
          potential[i] = G * (f.phi + d.phi);
        }
      }
      const double members_done = member_count;
      cell_terms_total += members_done * list.cells;
      pair_terms_total += members_done * (list.particles - 1);
      interactions += members_done * (list.cells + list.particles - 1);
    }
  }
  const auto evaluated = static_cast<double>(targets ? targets->size() : n);
  return {evaluated == 0 ? 0.0 : interactions / evaluated, cell_terms_total, pair_terms_total};
}

}  // namespace sphlab::gravity
