#include "sim/core/parallel.hpp"
#include "sim/core/simd.hpp"
#include "sim/tree/neighbours.hpp"

#include <omp.h>

#include <algorithm>
#include <numeric>

namespace sphlab::tree {

void NeighbourLists::Pool::ensure(std::size_t needed, std::size_t used) {
  if (needed <= capacity) return;
  const std::size_t grown = std::max(needed, 2 * capacity);
  std::unique_ptr<std::uint32_t[]> bigger(new std::uint32_t[grown]);
  std::copy(data.get(), data.get() + used, bigger.get());
  data = std::move(bigger);
  capacity = grown;
}

std::size_t NeighbourLists::total() const {
  return std::accumulate(count_.begin(), count_.end(), std::size_t{0});
}

namespace {

// Largest smoothing length inside each cell.
std::vector<double> cell_max_smoothing_length(const Octree& tree,
                                              std::span<const double> smoothing_length) {
  const auto& nodes = tree.nodes();
  const auto& leaves = tree.leaves();
  std::vector<double> h_max(nodes.size(), 0.0);
  const auto leaf_count = static_cast<std::ptrdiff_t>(leaves.size());
#pragma omp parallel for schedule(static) if (leaf_count > parallel_threshold / 32)
  for (std::ptrdiff_t l = 0; l < leaf_count; ++l) {
    const auto& leaf = nodes[leaves[l]];
    h_max[leaves[l]] = *std::max_element(smoothing_length.begin() + leaf.begin,
                                         smoothing_length.begin() + leaf.end);
  }
  // Children follow their parents in the node array: one backward pass fills the cells.
  for (std::size_t i = nodes.size(); i-- > 0;) {
    const auto& node = nodes[i];
    for (int c = 0; !node.is_leaf() && c < node.child_count; ++c)
      h_max[i] = std::max(h_max[i], h_max[node.first_child + c]);
  }
  return h_max;
}

// The search works on the largest cells of at most this many particles, not on the octree's
// leaves (at most 32, which suits gravity): one walk then serves twice the particles and each
// particle tests half as many candidate ranges; larger cells would test more distances than
// the walks they save are worth (the sizes measured: sim/gravity/README.md).
constexpr std::uint32_t search_cell_size = 64;

bool is_search_cell(const Octree::Node& node) {
  return node.is_leaf() || node.count() <= search_cell_size;
}

// The search cells in Morton order.
std::vector<std::uint32_t> search_cells(const Octree& tree) {
  const auto& nodes = tree.nodes();
  std::vector<std::uint32_t> cells, stack{0};
  while (!stack.empty()) {
    const std::uint32_t c = stack.back();
    stack.pop_back();
    if (is_search_cell(nodes[c])) {
      cells.push_back(c);
      continue;
    }
    for (int k = nodes[c].child_count; k-- > 0;) stack.push_back(nodes[c].first_child + k);
  }
  return cells;
}

}  // namespace

namespace {

// Appends to `out` every j in [begin, end), j != i, with |x_j - x_i| <= max(h_i, h_j); returns
// the new end. `out` must have room for end - begin + scan_slack more entries: with AVX-512 each
// batch of eight candidates is compressed in a register and stored whole (compressing to memory
// is microcoded on AMD's cores), so the lanes past the count land beyond it, where the next
// store overwrites them or the pool's slack takes them. With the portable lanes a plain loop,
// which took a sixth less than the emulated lanes on AVX2.
// Separations are taken through `boundary` (sim/core/domain.hpp): the minimum image in a
// periodic box, unchanged in open space.
constexpr std::size_t scan_slack = 8;
template <class Boundary>
std::uint32_t* scan_range(const Boundary& boundary, const double* x, const double* y,
                          const double* z, const double* h, std::uint32_t begin, std::uint32_t end,
                          std::uint32_t i, std::uint32_t* out) {
#if defined(SPHLAB_SIMD_LANES_AVX512)
  using D = simd::Double8;
  const D xi = D::broadcast(x[i]), yi = D::broadcast(y[i]), zi = D::broadcast(z[i]);
  const D hi = D::broadcast(h[i]);
  const simd::Index8 self = simd::Index8::broadcast(i);
  for (std::uint32_t j = begin; j < end; j += 8) {
    const simd::Mask valid = simd::first_lanes(end - j);
    const D dx = boundary.component(D::load(valid, x + j) - xi, 0);
    const D dy = boundary.component(D::load(valid, y + j) - yi, 1);
    const D dz = boundary.component(D::load(valid, z + j) - zi, 2);
    const D d2 = fma(dx, dx, fma(dy, dy, dz * dz));
    const D hij = max(hi, D::load(valid, h + j));
    const simd::Index8 index = simd::Index8::sequence(j);
    const simd::Mask near = less_equal(d2, hij * hij, valid) & not_equal(index, self);
    compress(near, index).store(out);
    out += simd::lane_count(near);
  }
#else
  for (std::uint32_t j = begin; j < end; ++j) {
    const double dx = boundary.component(x[j] - x[i], 0), dy = boundary.component(y[j] - y[i], 1);
    const double dz = boundary.component(z[j] - z[i], 2);
    const double hij = std::max(h[i], h[j]);
    if (dx * dx + dy * dy + dz * dz <= hij * hij && j != i) *out++ = j;
  }
#endif
  return out;
}

// Squared distance between two boxes, and from a point to a box, through `boundary`: in a
// periodic box the smallest over the images, a lower bound of every pair's minimum-image
// distance, so no cell holding a neighbour is passed over. Open space gives the octree's own.
template <class Boundary>
double box_distance2(const Boundary& boundary, const Vec3& a_min, const Vec3& a_max,
                     const Vec3& b_min, const Vec3& b_max) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double gap = boundary.gap(a_min[k], a_max[k], b_min[k], b_max[k], k);
    d2 += gap * gap;
  }
  return d2;
}
template <class Boundary>
double point_box_distance2(const Boundary& boundary, const Vec3& p, const Vec3& b_min,
                           const Vec3& b_max) {
  return box_distance2(boundary, p, p, b_min, b_max);
}

}  // namespace

template <class Boundary>
void NeighbourLists::search(const Boundary& boundary, const Octree& tree,
                            std::span<const Vec3> positions,
                            std::span<const double> smoothing_length, NeighbourLists& out,
                            const ActiveSet* active) {
  const std::size_t n = positions.size();
  // Room for about the last search's lists in every pool before starting: a pool that grows
  // mid-search copies what it holds (most of a hundred megabytes at 1e6 particles).
  const std::size_t last_total = out.count_.size() == n ? out.total() : 0;
  out.start_.assign(n, nullptr);
  out.count_.assign(n, 0);
  if (n == 0) return;
  const auto& nodes = tree.nodes();
  const std::vector<std::uint32_t> cells = search_cells(tree);
  const std::vector<double> h_max = cell_max_smoothing_length(tree, smoothing_length);
  // Coordinates as separate arrays, so the distance tests run eight at a time.
  auto& soa = out.coordinates_;
  soa.resize(3 * n);
  double* x = soa.data();
  double* y = x + n;
  double* z = y + n;
  const auto count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (count > parallel_threshold)
  for (std::ptrdiff_t i = 0; i < count; ++i) {
    x[i] = positions[i].x();
    y[i] = positions[i].y();
    z[i] = positions[i].z();
  }
  const double* h = smoothing_length.data();

  const int threads = omp_get_max_threads();
  if (static_cast<int>(out.pools_.size()) < threads) out.pools_.resize(threads);
  // An even share plus a quarter: the dynamic schedule hands threads uneven shares of leaves.
  for (auto& pool : out.pools_) pool.ensure(last_total / static_cast<std::size_t>(threads) * 5 / 4, 0);
  auto& offset = out.offset_;  // into the pool of the thread that wrote particle i
  auto& pool_of = out.pool_of_;
  offset.resize(n);
  pool_of.resize(n);

  const auto cell_count = static_cast<std::ptrdiff_t>(cells.size());
#pragma omp parallel if (static_cast<std::ptrdiff_t>(n) > heavy_parallel_threshold)
  {
    const int thread = omp_get_thread_num();
    auto& pool = out.pools_[thread];
    std::size_t used = 0;
    std::vector<std::uint32_t> stack;
    std::vector<std::uint32_t> candidates;  // search cells that may hold neighbours of this one
#pragma omp for schedule(dynamic, 8)
    for (std::ptrdiff_t l = 0; l < cell_count; ++l) {
      const std::uint32_t a = cells[l];
      const auto& cell = nodes[a];
      const auto is_active = [&](std::uint32_t i) { return !active || active->contains(i); };
      bool any_active = false;
      for (std::uint32_t i = cell.begin; i < cell.end && !any_active; ++i) any_active = is_active(i);
      if (!any_active) continue;
      candidates.clear();
      std::size_t reach_count = 0;  // an upper bound on any particle's list in this cell
      stack.assign(1, 0);
      while (!stack.empty()) {
        const std::uint32_t b = stack.back();
        stack.pop_back();
        const auto& node = nodes[b];
        const double reach = std::max(h_max[a], h_max[b]);
        if (box_distance2(boundary, cell.box_min, cell.box_max, node.box_min, node.box_max) >
            reach * reach)
          continue;
        if (is_search_cell(node)) {
          candidates.push_back(b);
          reach_count += node.count();
        } else {
          for (int c = node.child_count; c-- > 0;) stack.push_back(node.first_child + c);
        }
      }
      pool.ensure(used + cell.count() * reach_count + scan_slack, used);
      for (std::uint32_t i = cell.begin; i < cell.end; ++i) {
        offset[i] = used;
        pool_of[i] = static_cast<std::uint16_t>(thread);
        if (!is_active(i)) continue;
        const Vec3 xi = positions[i];
        const double hi = h[i];
        std::uint32_t* const first = pool.data.get() + used;
        std::uint32_t* last = first;
        for (const std::uint32_t b : candidates) {
          const auto& node = nodes[b];
          const double reach = std::max(hi, h_max[b]);
          if (point_box_distance2(boundary, xi, node.box_min, node.box_max) > reach * reach)
            continue;
          last = scan_range(boundary, x, y, z, h, node.begin, node.end, i, last);
        }
        out.count_[i] = static_cast<std::uint32_t>(last - first);
        used += out.count_[i];
      }
    }
  }
  // The pools no longer grow: turn (pool, offset) into pointers.
#pragma omp parallel for schedule(static) if (count > parallel_threshold)
  for (std::ptrdiff_t i = 0; i < count; ++i)
    out.start_[i] = out.pools_[pool_of[i]].data.get() + offset[i];
}

void find_neighbours(const Octree& tree, std::span<const Vec3> positions,
                     std::span<const double> smoothing_length, NeighbourLists& out,
                     const ActiveSet* active, const Domain& domain) {
  with_boundary(domain, [&](const auto& boundary) {
    NeighbourLists::search(boundary, tree, positions, smoothing_length, out, active);
  });
}

std::vector<std::vector<std::uint32_t>> brute_force_neighbours(
    std::span<const Vec3> positions, std::span<const double> smoothing_length,
    const Domain& domain) {
  const std::size_t n = positions.size();
  std::vector<std::vector<std::uint32_t>> lists(n);
  with_boundary(domain, [&](const auto& boundary) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        const double hij = std::max(smoothing_length[i], smoothing_length[j]);
        if (i != j && boundary.separation(positions[j] - positions[i]).squaredNorm() <= hij * hij)
          lists[i].push_back(static_cast<std::uint32_t>(j));
      }
  });
  return lists;
}

}  // namespace sphlab::tree
