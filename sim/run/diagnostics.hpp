#pragma once

#include "sim/core/vec.hpp"

namespace sphlab {

// Conserved quantities and health of the state, all SI.
struct Diagnostics {
  double time = 0;
  double dt = 0;
  double kinetic_energy = 0;
  double internal_energy = 0;
  double potential_energy = 0;
  double accreted_energy = 0;  // removed with gas absorbed by point masses, cumulative
  double total_energy() const { return kinetic_energy + internal_energy + potential_energy; }
  // What the discretisation conserves: the energy now plus what accretion took out.
  double conserved_energy() const { return total_energy() + accreted_energy; }
  Vec3 momentum = Vec3::Zero();
  Vec3 angular_momentum = Vec3::Zero();  // about the origin, point-mass spins included
  // Of the moving matter (gas and free point masses): the scales of the conservation errors.
  double mass = 0;              // kg
  double mass_moment = 0;       // sum m |x|^2 about the origin, kg m^2
  double mean_neighbours = 0;
  double min_smoothing_length = 0;
  double max_smoothing_length = 0;
  double max_density = 0;
  bool finite() const;  // energies, momenta and angular momenta all finite
};

// How far a run has drifted from the quantities the scheme conserves, relative to scales fixed
// by its start state. One definition for every printout, benchmark and report:
//  energy: |E - E_0| / E_s with E_s = (|E_kin| + |E_int| + |E_pot|)_0 (accretion's energy
//    counted), the energy the system has to exchange between its reservoirs;
//  momentum: |p - p_0| / sqrt(2 M E_s), the largest momentum matter of mass M could carry with
//    kinetic energy E_s (|p| <= sum m|v| <= sqrt(M sum m v^2), Cauchy-Schwarz): unlike sum m|v|
//    it is not zero for a system that starts at rest and does not change as the run goes;
//  angular momentum: |L - L_0| / max(sqrt(2 E_s sum m |x|^2), |L_0|), the same bound for
//    L = sum m x × v about the origin, or the system's own spin where that is larger.
struct ConservationErrors {
  double energy = 0, momentum = 0, angular_momentum = 0;
};
ConservationErrors conservation_errors(const Diagnostics& start, const Diagnostics& now);

}  // namespace sphlab
