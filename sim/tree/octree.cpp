#include "sim/core/parallel.hpp"
#include "sim/tree/octree.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <utility>

#include "sim/tree/morton.hpp"

#include <omp.h>

namespace sphlab::tree {

namespace {

struct Bounds {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());
};

Bounds bounding_box(std::span<const Vec3> positions) {
  Bounds total;
  const auto n = static_cast<std::ptrdiff_t>(positions.size());
#pragma omp parallel if (n > light_parallel_threshold)
  {
    Bounds mine;
#pragma omp for schedule(static) nowait
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      mine.min = mine.min.cwiseMin(positions[i]);
      mine.max = mine.max.cwiseMax(positions[i]);
    }
#pragma omp critical
    {
      total.min = total.min.cwiseMin(mine.min);
      total.max = total.max.cwiseMax(mine.max);
    }
  }
  return total;
}

// LSD radix sort of (key, index) pairs, 11-bit digits: six passes cover the 63-bit keys. Each
// thread counts and scatters its own contiguous share; the write offsets run over (digit,
// thread), so equal digits keep their order and every pass is stable, as LSD needs.
void radix_sort(std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& index,
                std::vector<std::uint64_t>& keys_tmp, std::vector<std::uint32_t>& index_tmp) {
  constexpr int digit_bits = 11;
  constexpr std::size_t buckets = std::size_t{1} << digit_bits;
  const std::size_t n = keys.size();
  keys_tmp.resize(n);
  index_tmp.resize(n);
  const bool threaded = static_cast<std::ptrdiff_t>(n) > 16 * parallel_threshold;
  std::vector<std::size_t> count(buckets * static_cast<std::size_t>(omp_get_max_threads()));
  for (int shift = 0; shift < 64; shift += digit_bits) {
    bool all_alike = false;  // every key has the same digit here: the pass would change nothing
#pragma omp parallel if (threaded)
    {
      const auto threads = static_cast<std::size_t>(omp_get_num_threads());
      const auto t = static_cast<std::size_t>(omp_get_thread_num());
      const std::size_t lo = n * t / threads, hi = n * (t + 1) / threads;
      std::size_t* mine = count.data() + t * buckets;
      std::fill(mine, mine + buckets, 0);
      for (std::size_t i = lo; i < hi; ++i) ++mine[(keys[i] >> shift) & (buckets - 1)];
#pragma omp barrier
#pragma omp single
      {
        std::size_t running = 0;
        for (std::size_t b = 0; b < buckets; ++b) {
          const std::size_t before = running;
          for (std::size_t u = 0; u < threads; ++u)
            running += std::exchange(count[u * buckets + b], running);
          all_alike = all_alike || running - before == n;
        }
      }
      if (!all_alike)
        for (std::size_t i = lo; i < hi; ++i) {
          const std::size_t slot = mine[(keys[i] >> shift) & (buckets - 1)]++;
          keys_tmp[slot] = keys[i];
          index_tmp[slot] = index[i];
        }
    }
    if (all_alike) continue;
    keys.swap(keys_tmp);
    index.swap(index_tmp);
  }
}

}  // namespace

std::span<const std::uint32_t> Octree::build(std::span<const Vec3> positions, int leaf_size) {
  leaf_size_ = std::max(1, leaf_size);
  const std::size_t n = positions.size();
  nodes_.clear();
  leaves_.clear();
  auto& order = order_;
  order.resize(n);
  keys_.resize(n);
  if (n == 0) return order;

  // Morton keys on a cubic grid over the bounding box.
  const Bounds bounds = bounding_box(positions);
  const double extent = std::max((bounds.max - bounds.min).maxCoeff(), 1e-300);
  extent_ = extent;
  const double cells = static_cast<double>(1u << morton_bits_per_axis);
  const double scale = (cells - 1.0) / extent;
  const auto count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (count > light_parallel_threshold)
  for (std::ptrdiff_t i = 0; i < count; ++i) {
    const Vec3 grid = (positions[i] - bounds.min) * scale;
    keys_[i] = morton_key(static_cast<std::uint32_t>(grid.x()), static_cast<std::uint32_t>(grid.y()),
                          static_cast<std::uint32_t>(grid.z()));
    order[i] = static_cast<std::uint32_t>(i);
  }
  radix_sort(keys_, order, scratch_keys_, scratch_order_);

  // Cells, depth first: a node's children are appended next to each other, then each child's
  // subtree in turn, so every subtree is a contiguous run of nodes (walks stay in cache) and
  // parents always precede their children.
  nodes_.reserve(2 * n / leaf_size_ + 16);
  Node root;
  root.begin = 0;
  root.end = static_cast<std::uint32_t>(n);
  nodes_.push_back(root);
  split_subtree(0);

  for (std::uint32_t i = 0; i < nodes_.size(); ++i)
    if (nodes_[i].is_leaf()) leaves_.push_back(i);
  std::sort(leaves_.begin(), leaves_.end(),
            [this](std::uint32_t a, std::uint32_t b) { return nodes_[a].begin < nodes_[b].begin; });

  // Boxes from the points in their new order, read through the permutation.
  auto& sorted = scratch_positions_;
  sorted.resize(n);
#pragma omp parallel for schedule(static) if (count > light_parallel_threshold)
  for (std::ptrdiff_t k = 0; k < count; ++k) sorted[k] = positions[order[k]];
  compute_boxes(sorted);
  return order;
}

void Octree::split(std::uint32_t node_index) {
  const Node node = nodes_[node_index];
  if (static_cast<int>(node.count()) <= leaf_size_ || node.level >= morton_bits_per_axis) return;
  // Keys are sorted, so each octant is a contiguous sub-range: find its end by binary search.
  const auto first = keys_.begin() + node.begin;
  const auto last = keys_.begin() + node.end;
  auto lo = first;
  const auto child_start = static_cast<std::int32_t>(nodes_.size());
  std::uint8_t children = 0;
  for (unsigned octant = 0; octant < 8 && lo != last; ++octant) {
    const auto hi = std::partition_point(
        lo, last, [&](std::uint64_t key) { return octant_at_level(key, node.level) <= octant; });
    if (hi != lo) {
      Node child;
      child.begin = static_cast<std::uint32_t>(lo - keys_.begin());
      child.end = static_cast<std::uint32_t>(hi - keys_.begin());
      child.level = static_cast<std::uint8_t>(node.level + 1);
      child.parent = static_cast<std::int32_t>(node_index);
      nodes_.push_back(child);
      ++children;
    }
    lo = hi;
  }
  nodes_[node_index].first_child = child_start;
  nodes_[node_index].child_count = children;
}

void Octree::split_subtree(std::uint32_t node_index) {
  split(node_index);
  const Node node = nodes_[node_index];
  for (int k = 0; k < node.child_count; ++k) split_subtree(node.first_child + k);
}

void Octree::refit(std::span<const Vec3> sorted_positions) { compute_boxes(sorted_positions); }

void Octree::compute_boxes(std::span<const Vec3> sorted_positions) {
  const auto leaf_count = static_cast<std::ptrdiff_t>(leaves_.size());
  const auto n = static_cast<std::ptrdiff_t>(sorted_positions.size());
#pragma omp parallel for schedule(static) if (n > light_parallel_threshold)
  for (std::ptrdiff_t l = 0; l < leaf_count; ++l) {
    Node& leaf = nodes_[leaves_[l]];
    Vec3 lo = sorted_positions[leaf.begin];
    Vec3 hi = lo;
    for (std::uint32_t i = leaf.begin + 1; i < leaf.end; ++i) {
      lo = lo.cwiseMin(sorted_positions[i]);
      hi = hi.cwiseMax(sorted_positions[i]);
    }
    leaf.box_min = lo;
    leaf.box_max = hi;
  }
  // Children always come after their parent, so a reverse sweep sees children first.
  for (std::size_t i = nodes_.size(); i-- > 0;) {
    Node& node = nodes_[i];
    if (node.is_leaf()) continue;
    node.box_min = nodes_[node.first_child].box_min;
    node.box_max = nodes_[node.first_child].box_max;
    for (int c = 1; c < node.child_count; ++c) {
      node.box_min = node.box_min.cwiseMin(nodes_[node.first_child + c].box_min);
      node.box_max = node.box_max.cwiseMax(nodes_[node.first_child + c].box_max);
    }
  }
}

}  // namespace sphlab::tree
