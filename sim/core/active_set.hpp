#pragma once

#include <cstddef>
#include <cstdint>
#include <numeric>
#include <span>
#include <vector>

namespace sphlab {

// The particles whose forces a step evaluates: all of them with global steps, or those whose
// step ends now with block steps (thesis §7.2.4). Indices ascend, in the particles' current
// (tree) order; an instance is reused from step to step so that nothing is allocated.
class ActiveSet {
 public:
  void select_all(std::size_t n) {
    all_ = true;
    flags_.clear();
    indices_.resize(n);
    std::iota(indices_.begin(), indices_.end(), std::uint32_t{0});
  }
  template <class IsActive>
  void select(std::size_t n, IsActive&& is_active) {
    all_ = false;
    flags_.assign(n, 0);
    indices_.clear();
    for (std::size_t i = 0; i < n; ++i)
      if (is_active(i)) {
        flags_[i] = 1;
        indices_.push_back(static_cast<std::uint32_t>(i));
      }
    if (indices_.size() == n) select_all(n);
  }

  std::span<const std::uint32_t> indices() const { return indices_; }
  std::size_t size() const { return indices_.size(); }
  bool is_all() const { return all_; }
  bool contains(std::size_t i) const { return all_ || flags_[i]; }

 private:
  bool all_ = true;
  std::vector<char> flags_;  // empty when all are active
  std::vector<std::uint32_t> indices_;
};

// The particle the k-th iteration of a loop over `active` works on (every particle if null), and
// the loop's length.
inline std::size_t particle_at(const ActiveSet* active, std::size_t k) {
  return active ? active->indices()[k] : k;
}
inline std::size_t loop_count(const ActiveSet* active, std::size_t n) {
  return active ? active->size() : n;
}

}  // namespace sphlab
