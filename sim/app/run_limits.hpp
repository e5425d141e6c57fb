// What the machine can run, checked before a command starts: how many threads, and whether a
// scene's particles fit in memory. A request beyond either is bad input (exit 2) with a short
// message, instead of a crash inside the OpenMP runtime or an allocation that fails (or
// swaps the machine to a halt) minutes into a run.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace sphlab::app {

// The most threads --threads accepts: four per processor this process may run on. Results do not
// depend on the thread count and threads beyond the processors only take turns on them, so more
// never helps; each one still costs its stack and its own neighbour pools, and libgomp cannot
// start tens of thousands (it crashes). Four per processor leaves room to oversubscribe on purpose.
int max_threads();

// Why `text` is not a thread count for --threads (one short sentence), or "" when it is a
// whole number from 1 to max_threads().
std::string threads_problem(const std::string& text);

// The memory this process can have: the least of the machine's physical memory, its cgroup's
// limit (cgroup v2 memory.max of its own group or an ancestor, or v1's limit_in_bytes) and the
// address-space limit (ulimit -v), with which of them it is.
struct MemoryLimit {
  std::uint64_t bytes = 0;
  std::string source;
};
MemoryLimit memory_limit();

// The bytes `sphlab run` needs for `particles` gas particles whose neighbour lists hold about
// `neighbours` entries each (0 with hydrodynamics off), on `threads` threads: the particle arrays,
// neighbour lists, the octree, each thread's gravity sums, frames in flight to the renderer, and a
// fixed part for the renderer and encoder. Checked against runs' measured peak memory.
std::uint64_t run_memory_estimate(std::size_t particles, double neighbours, int threads);

// "" when `particles` fit in memory_limit(); else "needs ~X GB of memory, and this machine has Y
// GB" (or "this process may use Y GB (SOURCE)" where a cgroup or ulimit sets the limit).
std::string memory_problem(std::size_t particles, double neighbours, int threads);

}  // namespace sphlab::app
