#pragma once

#include <algorithm>
#include <cmath>

#include "sim/core/active_set.hpp"
#include "sim/core/parallel.hpp"
#include "sim/core/particles.hpp"

namespace sphlab::smoothing {

struct Settings {
  double target_neighbours = 57;  // thesis §3.3: 57 support particles in 3D (Liu & Liu 2003)
  double h_min = 0;               // m; 0: no lower bound
  double h_max = 0;               // m; 0: no upper bound
};

// Thesis eq. (49): h_i <- h_i (1/2) [1 + (N_target / N_i)^(1/3)], from how many neighbours the
// current h_i found. An isolated particle (N_i = 0) at most doubles its h per update.
inline double updated_smoothing_length(double h, double neighbours, const Settings& s) {
  const double ratio = neighbours > 0 ? std::cbrt(s.target_neighbours / neighbours) : 3.0;
  double updated = h * 0.5 * (1.0 + std::min(ratio, 3.0));
  if (s.h_min > 0) updated = std::max(updated, s.h_min);
  if (s.h_max > 0) updated = std::min(updated, s.h_max);
  return updated;
}

struct Change {
  double mean = 0;  // mean |dh| / h over the particles
};

// Applies eq. (49) to every particle, or every active one; returns how much h changed.
inline Change adapt_smoothing_lengths(Particles& p, const Settings& s,
                                      const ActiveSet* active = nullptr) {
  const auto n = static_cast<std::ptrdiff_t>(loop_count(active, p.size()));
  // The mean decides when the initial relaxation stops: summed in an order fixed by the thread
  // count, so that runs repeat.
  const double sum = ordered_sum<double>(
      n, 0.0,
      [&](std::ptrdiff_t k) {
        const std::size_t i = particle_at(active, k);
        const double h = p.smoothing_length[i];
        const double updated = updated_smoothing_length(h, p.neighbour_count[i], s);
        const double change = std::abs(updated - h) / h;
        p.smoothing_length[i] = updated;
        return change;
      },
      n > parallel_threshold);
  return {n > 0 ? sum / static_cast<double>(n) : 0.0};
}

}  // namespace sphlab::smoothing
