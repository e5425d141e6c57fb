#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "sim/core/active_set.hpp"
#include "sim/core/particles.hpp"

namespace sphlab::sinks {

struct AccretionResult {
  std::size_t absorbed = 0;
  // J: E_before - E_after of E_kin + E_int + E_pot. Negative when the absorbed gas was bound:
  // its binding energy leaves with it.
  double energy_removed = 0;
  std::size_t sinks_formed = 0;

  AccretionResult& operator+=(const AccretionResult& other) {
    absorbed += other.absorbed;
    energy_removed += other.energy_removed;
    sinks_formed += other.sinks_formed;
    return *this;
  }
};

// Merges the gas particles of `group` into point mass `index` (a new sink may start with zero
// mass). Mass and linear momentum are added to the point, which moves to the joint centre of
// mass; the orbital angular momentum about that centre goes into the point's spin, so total
// angular momentum (orbital + spin) is conserved to round-off. The integrator's stored rates
// become the mass-weighted ones, so sum m a stays zero and momentum stays conserved. The kinetic
// energy of the relative motion, the internal energy and the change of potential energy leave
// the system and are returned. The group is flagged in `absorbed` (removing it is the caller's).
// Needs the gas potentials of the last force evaluation at the current positions.
double absorb(Particles& gas, std::vector<PointMass>& points, std::size_t index,
              std::span<const std::size_t> group, std::vector<char>& absorbed, double softening,
              double G);

// Accretion onto the live point masses with an accretion radius, of the candidate gas particles
// (all if null) not yet flagged:
//   - a planet absorbs whatever reaches its radius (it hit the surface);
//   - a sink (Bate, Bonnell & Price 1995) absorbs gas inside its accretion radius that is bound to
//     it, (1/2)|v_i - v_s|^2 - G M_s / sqrt(r^2 + eps^2) < 0 with the pair's softening eps, and,
//     with `angular_momentum_check`, whose specific angular momentum about it is below a circular
//     orbit's at the accretion radius, |r x v| < sqrt(G M_s r_acc); of several such sinks, the
//     one it is most bound to.
// Each particle goes to one point. Absorbed gas is flagged in `absorbed`, sized to the gas.
AccretionResult accrete(Particles& gas, std::vector<PointMass>& points, double softening, double G,
                        const ActiveSet* candidates, bool angular_momentum_check,
                        std::vector<char>& absorbed);

}  // namespace sphlab::sinks
