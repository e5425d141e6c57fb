#pragma once

// Wall seconds a Simulation spends in each part of its step, for `sphlab bench step`. One clock
// read per phase boundary (a few dozen per step, tens of nanoseconds each): cheap enough to stay
// on in every run, so the bench times the very code a run executes.
#include <array>
#include <chrono>
#include <cstddef>
#include <string_view>

namespace sphlab {

enum class Phase : std::size_t {
  tree,          // octree build (Morton sort and permutation of the fields) or refit
  neighbours,    // neighbour lists
  smoothing,     // new smoothing lengths, thesis eq. (49)
  density,       // density sum, thesis eq. (7)
  eos,           // pressure and sound speed (active particles and their inactive neighbours)
  hydro_forces,  // pressure and viscous forces, heating, divergence, max mu: eq. (30)-(34), (57)
  gravity,       // self-gravity, the point masses, the potential energy
  integration,   // predictor/corrector or drift/kick, time steps, bins, the neighbour limiter
  sinks,         // sink formation and accretion
  count
};

inline constexpr std::array<std::string_view, static_cast<std::size_t>(Phase::count)> phase_names{
    "tree", "neighbours", "smoothing", "density", "eos",
    "hydro_forces", "gravity", "integration", "sinks"};

class PhaseTimes {
 public:
  using Clock = std::chrono::steady_clock;

  // Starts timing: what follows until the next lap() belongs to that lap's phase.
  void start() { last_ = Clock::now(); }
  // Adds the time since start() or the previous lap() to `phase`.
  void lap(Phase phase) {
    const Clock::time_point now = Clock::now();
    seconds_[static_cast<std::size_t>(phase)] += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }
  double seconds(Phase phase) const { return seconds_[static_cast<std::size_t>(phase)]; }
  double total() const {
    double sum = 0;
    for (const double s : seconds_) sum += s;
    return sum;
  }
  void reset() { seconds_.fill(0.0); }

 private:
  std::array<double, static_cast<std::size_t>(Phase::count)> seconds_{};
  Clock::time_point last_ = Clock::now();
};

}  // namespace sphlab
