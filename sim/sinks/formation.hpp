#pragma once

#include <vector>

#include "sim/core/active_set.hpp"
#include "sim/core/particles.hpp"
#include "sim/sinks/accretion.hpp"
#include "sim/tree/neighbours.hpp"

namespace sphlab::sinks {

// Sink particles (thesis §7.3; Bate, Bonnell & Price 1995): where gas collapses past what the
// resolution can follow, a point mass takes its place and swallows what falls in.
struct SinkSettings {
  bool enabled = false;
  double density_threshold = 0;  // kg/m^3: a gas particle denser than this may become a sink
  double accretion_radius = 0;   // m: the sink is formed from, and accretes, gas inside it
  // Bate et al.'s second accretion test: the gas's specific angular momentum about the sink is
  // below that of a circular orbit at the accretion radius, sqrt(G M r_acc).
  bool angular_momentum_check = true;
  double softening = 0;  // m: the sinks' Plummer softening (0: the gas softening)
};

// Forms sinks from the candidates (the particles whose forces are fresh), densest first. A
// candidate becomes a sink when
//   - its density exceeds the threshold,
//   - it is not inside any point mass's accretion radius,
//   - its neighbourhood converges, div v < 0 (eq. 57),
//   - it sits at a minimum of the potential: phi_i <= phi_j for every neighbour j,
//   - the group of gas inside the accretion radius around it is bound,
//     E_kin (about the group's centre-of-mass motion) + E_thermal ((3/2) P / rho per unit
//     mass) + E_pot (the group's own, softened pairs) < 0.
// The group is then merged into a new sink at rest in its centre of mass (absorb(): mass, momentum
// and angular momentum conserved, the energy that leaves returned). Absorbed gas is flagged, not
// removed. `gas.potential` must be that of the last force evaluation.
AccretionResult form_sinks(Particles& gas, std::vector<PointMass>& points,
                           const tree::NeighbourLists& neighbours, const ActiveSet& candidates,
                           const SinkSettings& settings, double softening, double G,
                           std::vector<char>& absorbed);

}  // namespace sphlab::sinks
