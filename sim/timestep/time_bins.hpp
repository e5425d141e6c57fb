#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "sim/core/active_set.hpp"
#include "sim/tree/neighbours.hpp"

namespace sphlab::timestep {

// The time-line of block steps (thesis §7.2.4, after Saitoh & Makino): a cycle, the longest step,
// is cut into 2^max_depth ticks, and a particle in bin k steps cycle / 2^k, i.e. 2^(max_depth - k)
// ticks. Ticks are integers, so "is this particle's step over" and "is it on a boundary of a
// larger bin" are exact questions.
using Tick = std::int64_t;
inline constexpr int max_depth = 40;  // bins 0..40: steps down to 1e-12 of the cycle
inline constexpr Tick cycle_ticks = Tick{1} << max_depth;
constexpr Tick bin_ticks(int bin) {
  return cycle_ticks >> bin;
}

// Saitoh & Makino (2009): a particle's step is at most this many times its neighbours' smallest.
inline constexpr double neighbour_step_ratio = 4.0;

// The bin of the largest power-of-two division of the cycle not above dt: the smallest k with
// cycle / 2^k <= dt (0 if dt >= cycle). max_depth + 1 when even the finest bin is longer than dt
// (the step has collapsed).
int bin_for_step(double dt, double cycle);

// A bin may move down (shorter steps) at any time but up only when synchronised: the step that
// starts at `now` must start on a boundary of its bin. Returns `wanted` or the first smaller-step
// bin for which that holds.
int aligned_bin(int wanted, Tick now);

// Saitoh & Makino's limiter on the active particles' new steps (seconds, in `time_step`): each is
// lowered to at most neighbour_step_ratio times the smallest step among its neighbours, where a
// neighbour's step is its new one if it is active too, else `current_step[j]`, the length of the
// step it is in. Repeated until nothing changes, so that a drop propagates through the active
// particles. `current_step` is scratch space for the inactive particles' values.
void limit_by_neighbours(std::span<double> time_step, std::span<double> current_step,
                         const ActiveSet& active, const tree::NeighbourLists& neighbours);

// The second half of the limiter: an inactive particle whose current step (step_end - step_begin)
// is more than neighbour_step_ratio times an active neighbour's new step is woken, its step cut to
// end with that neighbour's next step (the earliest such end over its active neighbours), which
// lies on the grid of every larger bin. Returns (particle, new step end) pairs, by particle.
struct Wake {
  std::uint32_t particle;
  Tick new_end;
};
std::vector<Wake> find_wakes(std::span<const Tick> step_begin, std::span<const Tick> step_end,
                             const ActiveSet& active, const tree::NeighbourLists& neighbours);

}  // namespace sphlab::timestep
