#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "sim/core/active_set.hpp"
#include "sim/core/domain.hpp"
#include "sim/core/vec.hpp"
#include "sim/tree/octree.hpp"

namespace sphlab::tree {

// For every particle, the indices of its neighbours j != i, in a fixed order that does not
// depend on the number of threads (so sums over them are reproducible).
class NeighbourLists {
 public:
  std::span<const std::uint32_t> of(std::size_t i) const { return {start_[i], count_[i]}; }
  std::size_t size() const { return count_.size(); }
  std::size_t total() const;

 private:
  friend void find_neighbours(const Octree&, std::span<const Vec3>, std::span<const double>,
                              NeighbourLists&, const ActiveSet*, const Domain&);
  // The search, with separations taken through an OpenSpace or a PeriodicBox.
  template <class Boundary>
  static void search(const Boundary& boundary, const Octree& tree, std::span<const Vec3> positions,
                     std::span<const double> smoothing_length, NeighbourLists& out,
                     const ActiveSet* active);
  // One per thread, kept between calls; grown without zero-filling (every entry read is
  // written first), since clearing ~10^8 indices each step would cost more than the search.
  struct Pool {
    std::unique_ptr<std::uint32_t[]> data;
    std::size_t capacity = 0;
    void ensure(std::size_t needed, std::size_t used);
  };
  std::vector<Pool> pools_;
  std::vector<double> coordinates_;  // x, y, z as separate arrays
  std::vector<const std::uint32_t*> start_;
  std::vector<std::uint32_t> count_;
  // Where each particle's list lies while the pools may still grow (kept between searches, as
  // the pools are: fresh megabytes each step cost page faults).
  std::vector<std::uint64_t> offset_;
  std::vector<std::uint16_t> pool_of_;
};

// Every pair with |r_ij| <= max(h_i, h_j) (thesis eq. 51: the symmetric support), found by
// walking the octree once per search cell (the largest cells of at most 64 particles). Arrays
// in the tree's (Morton) order. With `active`, only the active particles get lists (of active
// and inactive neighbours alike); the others' are empty. In a periodic domain r_ij is the
// minimum image and the cells' distances are taken across the faces (sim/core/domain.hpp);
// positions must lie in the box and every h at most Domain::max_support(), so that each
// neighbour is listed once.
void find_neighbours(const Octree& tree, std::span<const Vec3> positions,
                     std::span<const double> smoothing_length, NeighbourLists& out,
                     const ActiveSet* active = nullptr, const Domain& domain = {});

// The O(N^2) reference the tree search is tested against (minimum images in a periodic domain).
std::vector<std::vector<std::uint32_t>> brute_force_neighbours(
    std::span<const Vec3> positions, std::span<const double> smoothing_length,
    const Domain& domain = {});

}  // namespace sphlab::tree
