#include "sim/run/diagnostics.hpp"

#include <algorithm>
#include <cmath>

namespace sphlab {

bool Diagnostics::finite() const {
  return std::isfinite(conserved_energy()) && momentum.allFinite() && angular_momentum.allFinite();
}

ConservationErrors conservation_errors(const Diagnostics& start, const Diagnostics& now) {
  double energy_scale = std::abs(start.kinetic_energy) + std::abs(start.internal_energy) +
                        std::abs(start.potential_energy);
  if (!(energy_scale > 0)) energy_scale = 1;  // an empty system: absolute errors
  const double momentum_scale = std::sqrt(2 * start.mass * energy_scale);
  const double angular_scale = std::max(std::sqrt(2 * energy_scale * start.mass_moment),
                                        start.angular_momentum.norm());
  ConservationErrors e;
  e.energy = std::abs(now.conserved_energy() - start.conserved_energy()) / energy_scale;
  e.momentum = (now.momentum - start.momentum).norm() / std::max(momentum_scale, 1e-300);
  e.angular_momentum =
      (now.angular_momentum - start.angular_momentum).norm() / std::max(angular_scale, 1e-300);
  return e;
}

}  // namespace sphlab
