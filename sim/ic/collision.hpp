#pragma once

#include "sim/core/vec.hpp"

namespace sphlab::ic {

// Two bodies on a collision course, in their centre-of-mass frame.
struct CollisionSetup {
  Vec3 target_position, target_velocity;
  Vec3 impactor_position, impactor_velocity;
  double time_to_contact = 0;  // s, from the returned start to first contact
  double start_distance = 0;   // m, the separation actually used
};

// Puts a target (mass M1, radius R1) and an impactor (M2, R2) at separation `start_distance` on
// the two-body orbit that brings them into contact (centres R1 + R2 apart) with relative speed
// `impact_speed` at `impact_angle` between the relative velocity and the line of centres (0:
// head on; 45 degrees: the canonical Moon-forming impact). The orbit is found by integrating the
// point-mass two-body problem backwards from contact (leapfrog, steps of 1e-4 of the closest
// dynamical time), so it is exact to that integrator's error; the impactor approaches along -x
// in the x-y plane, the line of centres at contact along +x. A speed below the mutual escape
// speed is a bound orbit: then the start is at most 98% of its apocentre.
CollisionSetup collision_course(double target_mass, double target_radius, double impactor_mass,
                                double impactor_radius, double impact_speed, double impact_angle,
                                double start_distance, double G);

}  // namespace sphlab::ic
