#pragma once

#include <cstdint>
#include <span>

#include "sim/core/active_set.hpp"
#include "sim/core/vec.hpp"
#include "sim/gravity/multipoles.hpp"
#include "sim/tree/octree.hpp"

namespace sphlab::gravity {

struct BarnesHutSettings {
  double theta = 0.5;      // opening angle
  bool quadrupole = true;  // monopole only when false
  std::uint32_t group_size = 32;  // particles sharing one tree walk (at most a leaf)
};

struct GravityStats {
  // Terms summed per particle: particle-cell plus particle-particle (Barnes-Hut); for the
  // cell-cell method every cell-cell, particle-cell and particle-particle term counted once for
  // each side it acts on, over the number of particles.
  double interactions_per_particle = 0;
  double cell_interactions = 0;  // cell-cell and particle-cell terms in all
  double particle_pairs = 0;     // directly summed pairs in all (Barnes-Hut: one-sided terms)
};

// Barnes & Hut (1986), thesis §6.2: a cell of side s (its cube in the octree, the thesis's "cube
// size") whose centre of mass lies at distance d is used whole if
//   d > s / theta + delta,
// where delta is the distance from the centre of mass to the centre of the cell's particles' box,
// and s is that box's largest side (the cube would do; the box is tighter). The thesis's
// s/d < theta alone can accept a cell whose mass sits at its near edge; the delta term (Barnes
// 1994) bounds that offset. The walk is made once per group of a few neighbouring particles
// (Barnes 1990) with d the distance to the nearest point of the group's box, so the criterion
// holds for each of them, and the resulting list is summed for each in vectorised loops. Monopole, or
// monopole plus quadrupole. Forces are not symmetric between particles, so total momentum is
// not conserved (thesis §10.4).
// Arrays in tree order; adds to `acceleration`, overwrites `potential`. With `targets`, only the
// groups holding a target walk the tree, and only the targets' values are written (every particle
// is still a source): the cost is proportional to the number of targets.
GravityStats barnes_hut_gravity(const tree::Octree& tree, std::span<const CellMoments> moments,
                                std::span<const Vec3> position, std::span<const double> mass,
                                const BarnesHutSettings& settings, double softening, double G,
                                std::span<Vec3> acceleration, std::span<double> potential,
                                const ActiveSet* targets = nullptr);

}  // namespace sphlab::gravity
