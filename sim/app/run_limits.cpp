#include "sim/app/run_limits.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <limits>

#include "common/text.hpp"

namespace sphlab::app {

namespace {

// Bytes per gas particle, by what holds them.
// sim/core/particles.hpp: five Vec3 arrays (position, velocity, acceleration, previous
// acceleration, velocity correction), thirteen doubles, neighbour_count, step_begin and step_end,
// time_bin, id and body.
constexpr double particle_arrays = 5 * 24 + 13 * 8 + 4 + 2 * 8 + 1 + 4 + 2;
// Neighbour lists: 4-byte indices in per-thread pools sized a quarter over an even share.
constexpr double list_bytes_per_neighbour = 4 * 1.25;
// The search's own arrays (coordinates, list starts, counts, offsets, pool numbers).
constexpr double search_arrays = 3 * 8 + 8 + 4 + 8 + 2;
// Cells of the octree per particle: what makes the per-thread term below match the measured
// growth of memory with the thread count.
constexpr double cells_per_particle = 0.45;
// The octree: Morton keys, the order and their scratch copies, the positions' scratch copy,
// and its cells (64 bytes each, plus their gravity moments).
constexpr double tree_arrays = 8 + 4 + 8 + 4 + 24 + cells_per_particle * (64 + 160);
// Frames handed to the render thread (sim/app/frame_view): 30 bytes a particle each, the
// pipeline's queue of four plus the one being drawn and the splats it is drawn from.
constexpr double frames_in_flight = 6 * 30;
// The simulation's per-particle scratch (neighbour steps, flags, listed particles).
constexpr double simulation_scratch = 8 + 1 + 4;
// Each thread's gravity accumulators (sim/gravity/fmm.cpp): four doubles a particle and a local
// expansion (20 doubles) a cell.
constexpr double per_thread = 4 * 8 + cells_per_particle * 20 * 8;
// What the arrays above do not account for: neighbour lists longer than the target (eq. 51
// pairs by the larger of two smoothing lengths) and the allocator's slack. The peak resident
// memory of `run scenes/roche.toml` grew by 1.20 KB a particle on one thread and 1.31 KB on two
// between 2e4 and 1.2e5 particles; the terms above give 1.03 and 1.13 KB.
constexpr double unlisted = 175;
// Independent of the particles: OSMesa's framebuffers and llvmpipe, the encoder, the program
// (about 180 MB measured at 720p; 1080p frames and their queue take more).
constexpr double fixed_bytes = 256.0 * (1 << 20);

constexpr double gigabyte = 1e9;
constexpr const char* physical = "physical memory";

// A number in a file such as memory.max; "max" and anything unreadable give nothing.
std::uint64_t read_limit(const std::string& path) {
  std::ifstream in(path);
  std::string text;
  if (!(in >> text)) return 0;
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size() ? value : 0;
}

// The cgroup v2 group this process is in ("0::/user.slice/..." in /proc/self/cgroup).
std::string own_cgroup() {
  std::ifstream in("/proc/self/cgroup");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("0::", 0) == 0) return line.substr(3);
  return "/";
}

}  // namespace

int max_threads() {
  return 4 * std::max(1, omp_get_num_procs());
}

std::string threads_problem(const std::string& text) {
  const int most = max_threads();
  const std::string expected = fmt::format(
      "expected a whole number of threads from 1 to {} (four per processor of the {} "
      "this process may use)",
      most, omp_get_num_procs());
  long long count = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), count);
  if (error != std::errc() || end != text.data() + text.size() || count < 1 || count > most)
    return fmt::format("{}, got '{}'", expected, elide(text, 40));
  return "";
}

MemoryLimit memory_limit() {
  MemoryLimit limit{std::numeric_limits<std::uint64_t>::max(), physical};
  const auto consider = [&](std::uint64_t bytes, std::string source) {
    if (bytes > 0 && bytes < limit.bytes) limit = {bytes, std::move(source)};
  };
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0)
    consider(static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page), physical);
  // A group's limit holds for everything below it, so the tightest on the way up counts.
  std::string group = own_cgroup();
  if (group == "/") group.clear();
  while (true) {
    const std::string file = "/sys/fs/cgroup" + group + "/memory.max";
    consider(read_limit(file), "the cgroup limit in " + file);
    if (group.empty()) break;
    group.resize(group.rfind('/'));
  }
  consider(read_limit("/sys/fs/cgroup/memory/memory.limit_in_bytes"),
           "the cgroup limit in /sys/fs/cgroup/memory/memory.limit_in_bytes");
  if (rlimit address{}; ::getrlimit(RLIMIT_AS, &address) == 0 && address.rlim_cur != RLIM_INFINITY)
    consider(address.rlim_cur, "the address-space limit, ulimit -v");
  return limit;
}

std::uint64_t run_memory_estimate(std::size_t particles, double neighbours, int threads) {
  const double per_particle = particle_arrays + neighbours * list_bytes_per_neighbour +
                              search_arrays + tree_arrays + frames_in_flight + simulation_scratch +
                              std::max(threads, 1) * per_thread + unlisted;
  return static_cast<std::uint64_t>(fixed_bytes + per_particle * static_cast<double>(particles));
}

std::string memory_problem(std::size_t particles, double neighbours, int threads) {
  const std::uint64_t needed = run_memory_estimate(particles, neighbours, threads);
  const MemoryLimit limit = memory_limit();
  if (needed <= limit.bytes) return "";
  if (limit.source == physical)
    return fmt::format("needs ~{:.1f} GB of memory, and this machine has {:.1f} GB",
                       needed / gigabyte, limit.bytes / gigabyte);
  return fmt::format("needs ~{:.1f} GB of memory, and this process may use {:.1f} GB ({})",
                     needed / gigabyte, limit.bytes / gigabyte, limit.source);
}

}  // namespace sphlab::app
