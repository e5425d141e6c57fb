#include "sim/core/parallel.hpp"
#include "sim/core/particles.hpp"

#include <cassert>
#include <tuple>
#include <type_traits>

namespace sphlab {

namespace {

// Every per-particle array, once: adding a field to Particles means adding it here.
constexpr auto fields = std::make_tuple(
    &Particles::position, &Particles::velocity, &Particles::internal_energy, &Particles::mass,
    &Particles::smoothing_length, &Particles::acceleration, &Particles::previous_acceleration,
    &Particles::internal_energy_rate, &Particles::previous_internal_energy_rate,
    &Particles::velocity_correction, &Particles::energy_correction, &Particles::density,
    &Particles::pressure, &Particles::sound_speed, &Particles::velocity_divergence,
    &Particles::max_mu, &Particles::potential, &Particles::neighbour_count, &Particles::time_step,
    &Particles::step_begin, &Particles::step_end, &Particles::time_bin, &Particles::id,
    &Particles::body);

template <class Fn>
void for_each_field(Fn&& fn) {
  std::apply([&](auto... member) { (fn(member), ...); }, fields);
}

template <class T>
void permute_field(std::vector<T>& field, std::span<const std::uint32_t> order) {
  std::vector<T> reordered(field.size());
  const auto n = static_cast<std::ptrdiff_t>(order.size());
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
  for (std::ptrdiff_t k = 0; k < n; ++k) reordered[k] = field[order[k]];
  field.swap(reordered);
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
  assert(order.size() == size());
  for_each_field([&](auto member) { permute_field(this->*member, order); });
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
