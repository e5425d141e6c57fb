#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "sim/core/vec.hpp"

namespace sphlab::tree {

// An octree over points kept in Morton order, so that every cell is a contiguous index range.
// It knows only positions: the neighbour search and the gravity methods add what they need
// (largest smoothing length, multipole moments) in their own per-node arrays.
class Octree {
 public:
  struct Node {
    Vec3 box_min = Vec3::Zero();  // tight bounding box of the cell's points
    Vec3 box_max = Vec3::Zero();
    std::uint32_t begin = 0;  // points [begin, end) in Morton order
    std::uint32_t end = 0;
    std::int32_t first_child = -1;  // children are stored next to each other; -1: a leaf
    std::int32_t parent = -1;       // -1: the root
    std::uint8_t child_count = 0;
    std::uint8_t level = 0;

    bool is_leaf() const { return first_child < 0; }
    std::uint32_t count() const { return end - begin; }
  };

  // Sorts the points along the Morton curve and builds the cells. Returns the order (valid
  // until the next build): sorted index k holds the point that was at order[k]. The caller
  // must reorder its own arrays by it; every later call takes arrays in the new order.
  std::span<const std::uint32_t> build(std::span<const Vec3> positions, int leaf_size = 16);

  // Recomputes the bounding boxes for moved points without changing the cell structure.
  void refit(std::span<const Vec3> sorted_positions);

  const std::vector<Node>& nodes() const { return nodes_; }
  const Node& root() const { return nodes_.front(); }
  // Leaves in Morton order: the natural unit of work for threads.
  const std::vector<std::uint32_t>& leaves() const { return leaves_; }
  std::size_t size() const { return nodes_.empty() ? 0 : nodes_.front().count(); }
  int leaf_size() const { return leaf_size_; }
  // Side of the cube a cell stands for in the octree's subdivision (the root cube's side over
  // 2^level); the tight box inside it is usually smaller.
  double cell_side(const Node& node) const { return extent_ / static_cast<double>(1u << node.level); }

 private:
  void split(std::uint32_t node_index);
  void split_subtree(std::uint32_t node_index);
  void compute_boxes(std::span<const Vec3> sorted_positions);

  std::vector<Node> nodes_;
  std::vector<std::uint32_t> leaves_;
  std::vector<std::uint64_t> keys_;  // sorted Morton keys
  std::vector<std::uint32_t> order_;  // what build() returns
  // Kept between builds: allocating (and page-faulting) tens of megabytes afresh each step
  // cost as much as the sort.
  std::vector<std::uint64_t> scratch_keys_;
  std::vector<std::uint32_t> scratch_order_;
  std::vector<Vec3> scratch_positions_;
  int leaf_size_ = 16;
  double extent_ = 0;  // side of the root cube
};

// Squared distance between two axis-aligned boxes (0 if they overlap).
inline double box_distance2(const Vec3& a_min, const Vec3& a_max, const Vec3& b_min,
                            const Vec3& b_max) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double gap = std::max({0.0, b_min[k] - a_max[k], a_min[k] - b_max[k]});
    d2 += gap * gap;
  }
  return d2;
}

// Squared distance from a point to a box (0 inside).
inline double point_box_distance2(const Vec3& p, const Vec3& b_min, const Vec3& b_max) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double gap = std::max({0.0, b_min[k] - p[k], p[k] - b_max[k]});
    d2 += gap * gap;
  }
  return d2;
}

}  // namespace sphlab::tree
