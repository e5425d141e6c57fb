#include "sim/timestep/time_bins.hpp"

#include <algorithm>
#include <cmath>

#include "sim/core/parallel.hpp"

namespace sphlab::timestep {

int bin_for_step(double dt, double cycle) {
  if (!(dt > 0)) return max_depth + 1;
  if (dt >= cycle) return 0;
  // log2 gives the bin to within one; the comparisons make it exact.
  int bin = std::clamp(static_cast<int>(std::ceil(std::log2(cycle / dt))), 0, max_depth + 1);
  while (bin > 0 && std::ldexp(cycle, -(bin - 1)) <= dt) --bin;
  while (bin <= max_depth && std::ldexp(cycle, -bin) > dt) ++bin;
  return bin;
}

int aligned_bin(int wanted, Tick now) {
  int bin = wanted;
  while (now % bin_ticks(bin) != 0) ++bin;  // bin max_depth steps one tick: always aligned
  return bin;
}

void limit_by_neighbours(std::span<double> time_step, std::span<double> current_step,
                         const ActiveSet& active, const tree::NeighbourLists& neighbours) {
  const auto indices = active.indices();
  for (const std::uint32_t i : indices) current_step[i] = time_step[i];
  std::vector<double> limited(indices.size());
  const auto count = static_cast<std::ptrdiff_t>(indices.size());
  for (bool changed = true; changed;) {
    long lowered = 0;
    // Jacobi sweeps (read current_step, write `limited`), so threads never share a write.
#pragma omp parallel for schedule(static) reduction(+ : lowered) if (count > parallel_threshold)
    for (std::ptrdiff_t k = 0; k < count; ++k) {
      const std::uint32_t i = indices[k];
      double smallest = current_step[i];
      for (const std::uint32_t j : neighbours.of(i)) smallest = std::min(smallest, current_step[j]);
      limited[k] = std::min(current_step[i], neighbour_step_ratio * smallest);
      lowered += limited[k] < current_step[i];
    }
    for (std::ptrdiff_t k = 0; k < count; ++k) current_step[indices[k]] = limited[k];
    changed = lowered > 0;
  }
  for (const std::uint32_t i : indices) time_step[i] = current_step[i];
}

std::vector<Wake> find_wakes(std::span<const Tick> step_begin, std::span<const Tick> step_end,
                             const ActiveSet& active, const tree::NeighbourLists& neighbours) {
  std::vector<Wake> wakes;
  for (const std::uint32_t i : active.indices()) {
    const Tick step = step_end[i] - step_begin[i];  // the active particle's new step
    const auto ratio = static_cast<Tick>(neighbour_step_ratio);
    for (const std::uint32_t j : neighbours.of(i))
      if (!active.contains(j) && step_end[j] - step_begin[j] > ratio * step)
        wakes.push_back({j, step_begin[i] + step});
  }
  // One entry per particle: the earliest end asked for.
  std::sort(wakes.begin(), wakes.end(), [](const Wake& a, const Wake& b) {
    return a.particle != b.particle ? a.particle < b.particle : a.new_end < b.new_end;
  });
  wakes.erase(std::unique(wakes.begin(), wakes.end(),
                          [](const Wake& a, const Wake& b) { return a.particle == b.particle; }),
              wakes.end());
  std::erase_if(wakes, [&](const Wake& w) { return w.new_end >= step_end[w.particle]; });
  return wakes;
}

}  // namespace sphlab::timestep
