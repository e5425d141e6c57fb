#include "sim/core/parallel.hpp"
#include "sim/core/particles.hpp"

#include <cassert>
#include <type_traits>

namespace sphlab {

namespace {

template <class Fn>
void for_each_field(Fn&& fn) {
  std::apply([&](auto... member) { (fn(member), ...); }, particle_fields);
}

}  // namespace

void Particles::resize(std::size_t n) {
  // New elements are zero: Eigen's default constructor would leave vectors uninitialised.
  for_each_field([&](auto member) {
    auto& field = this->*member;
    if (is_optional_field(member) && field.empty()) return;
    using T = typename std::remove_reference_t<decltype(field)>::value_type;
    if constexpr (std::is_same_v<T, Vec3>)
      field.resize(n, Vec3::Zero());
    else if constexpr (std::is_same_v<T, Mat3>)
      field.resize(n, Mat3::Zero());
    else
      field.resize(n, T{});
  });
}

void Particles::permute(std::span<const std::uint32_t> order) {
  PermuteScratch scratch;
  permute(order, scratch);
}

void Particles::permute(std::span<const std::uint32_t> order, PermuteScratch& scratch) {
  assert(order.size() == size());
  const auto n = static_cast<std::ptrdiff_t>(order.size());
  for_each_field([&](auto member) {
    auto& field = this->*member;
    if (field.empty()) return;  // an optional field that is absent
    using Field = std::remove_reference_t<decltype(field)>;
    auto& reordered = std::get<Field>(scratch.arrays);
    reordered.resize(field.size());
#pragma omp parallel for schedule(static) if (n > light_parallel_threshold)
    for (std::ptrdiff_t k = 0; k < n; ++k) reordered[k] = field[order[k]];
    field.swap(reordered);
  });
}

void Particles::append(const Particles& other) {
  const std::size_t n = size(), m = other.size();
  const auto first_new_id = static_cast<std::uint32_t>(n);
  for_each_field([&](auto member) {
    auto& mine = this->*member;
    const auto& theirs = other.*member;
    if (mine.empty() && theirs.empty() && is_optional_field(member)) return;
    // An optional field present on one side only: zeros for the other's particles.
    using T = typename std::remove_reference_t<decltype(mine)>::value_type;
    const T zero = [] {
      if constexpr (std::is_base_of_v<Eigen::DenseBase<T>, T>)
        return T(T::Zero());
      else
        return T{};
    }();
    mine.resize(n, zero);
    mine.insert(mine.end(), theirs.begin(), theirs.end());
    mine.resize(n + m, zero);
  });
  for (std::size_t k = 0; k < other.size(); ++k)
    id[first_new_id + k] = first_new_id + static_cast<std::uint32_t>(k);
}

void Particles::remove_if(const std::vector<char>& flag) {
  assert(flag.size() == size());
  for_each_field([&](auto member) {
    auto& field = this->*member;
    if (field.empty()) return;  // an optional field that is absent
    std::size_t kept = 0;
    for (std::size_t k = 0; k < field.size(); ++k)
      if (!flag[k]) field[kept++] = field[k];
    field.resize(kept);
  });
}

}  // namespace sphlab
