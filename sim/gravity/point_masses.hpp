#pragma once

#include <span>
#include <vector>

#include "sim/core/active_set.hpp"
#include "sim/core/particles.hpp"

namespace sphlab::gravity {

// Gravity between the gas and the point masses (planets, sinks), and among the point masses:
// direct Plummer pairs (thesis eq. 41) with the larger of the two softening lengths. A fixed
// point mass is an external potential: it pulls but is not pulled.
// Adds to the accelerations and potentials of both; returns the potential energy of the
// point-mass/point-mass pairs (the gas side is in the gas potentials). With `active`, only the
// active gas particles' values change; the points feel all the gas.
double point_mass_gravity(Particles& gas, std::vector<PointMass>& points, double gas_softening,
                          double G, const ActiveSet* active = nullptr);

}  // namespace sphlab::gravity
