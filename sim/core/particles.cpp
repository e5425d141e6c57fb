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
    using T = typename std::remove_reference_t<decltype(field)>::value_type;
    if constexpr (std::is_same_v<T, Vec3>)
      field.resize(n, Vec3::Zero());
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
    using Field = std::remove_reference_t<decltype(field)>;
    auto& reordered = std::get<Field>(scratch.arrays);
    reordered.resize(field.size());
#pragma omp parallel for schedule(static) if (n > light_parallel_threshold)
    for (std::ptrdiff_t k = 0; k < n; ++k) reordered[k] = field[order[k]];
    field.swap(reordered);
  });
}

void Particles::append(const Particles& other) {
  const auto first_new_id = static_cast<std::uint32_t>(size());
  for_each_field([&](auto member) {
    auto& mine = this->*member;
    const auto& theirs = other.*member;
    mine.insert(mine.end(), theirs.begin(), theirs.end());
  });
  for (std::size_t k = 0; k < other.size(); ++k)
    id[first_new_id + k] = first_new_id + static_cast<std::uint32_t>(k);
}

void Particles::remove_if(const std::vector<char>& flag) {
  assert(flag.size() == size());
  for_each_field([&](auto member) {
    auto& field = this->*member;
    std::size_t kept = 0;
    for (std::size_t k = 0; k < field.size(); ++k)
      if (!flag[k]) field[kept++] = field[k];
    field.resize(kept);
  });
}

}  // namespace sphlab
