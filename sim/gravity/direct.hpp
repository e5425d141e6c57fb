#pragma once

#include <span>

#include "sim/core/active_set.hpp"
#include "sim/core/vec.hpp"

namespace sphlab::gravity {

// The reference: the exact Plummer-softened pair sum over all N^2 pairs (thesis eq. 41),
// threaded by giving each thread whole particles (a gather), so the result does not depend on
// the number of threads and every pair force is the same expression seen from either side.
// Adds to `acceleration`; overwrites `potential` (per unit mass, self term excluded); only for
// the targets if they are given (every particle is still a source).
void direct_gravity(std::span<const Vec3> position, std::span<const double> mass, double softening,
                    double G, std::span<Vec3> acceleration, std::span<double> potential,
                    const ActiveSet* targets = nullptr);

}  // namespace sphlab::gravity
