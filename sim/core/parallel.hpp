#pragma once

#include <omp.h>

#include <cstddef>
#include <vector>

namespace sphlab {

// Loops over fewer items than this run on one thread: a parallel region costs a few
// microseconds of wake-up and barrier, and on a busy machine a time slice, which small loops
// (a two-body test, a few hundred particles) cannot repay.
inline constexpr std::ptrdiff_t parallel_threshold = 4096;
// The same for loops that do a few operations per item (a copy, a min/max):
// with waiting threads asleep (sim/app/wait_policy), waking one on this virtual machine takes
// about as long as a thread takes to run some 10^5 such items itself.
inline constexpr std::ptrdiff_t light_parallel_threshold = 1 << 17;
// The same for loops whose items are heavy (a neighbour list, a tree walk).
inline constexpr std::ptrdiff_t heavy_parallel_threshold = 256;

// The sum of term(k) over k < n on the threads, in an order that the thread count alone fixes:
// each thread sums the block a static schedule gives it, and the blocks' sums are added in
// thread order. An OpenMP reduction adds the threads' sums in whatever order they finish, so
// with three or more threads a floating-point total could differ from run to run.
// `zero` is T's zero (Eigen's vectors do not zero themselves).
template <class T, class Term>
T ordered_sum(std::ptrdiff_t n, const T& zero, Term&& term, bool parallel) {
  std::vector<T> partial(static_cast<std::size_t>(omp_get_max_threads()), zero);
#pragma omp parallel if (parallel)
  {
    T sum = zero;
#pragma omp for schedule(static)
    for (std::ptrdiff_t k = 0; k < n; ++k) sum += term(k);
    partial[static_cast<std::size_t>(omp_get_thread_num())] = sum;
  }
  T total = zero;
  for (const T& sum : partial) total += sum;
  return total;
}

}  // namespace sphlab
