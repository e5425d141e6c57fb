#pragma once

#include <span>
#include <variant>
#include <vector>

#include "sim/core/vec.hpp"
#include "sim/gravity/barnes_hut.hpp"
#include "sim/gravity/fmm.hpp"
#include "sim/tree/octree.hpp"

namespace sphlab::gravity {

struct DirectSettings {};

// The self-gravity methods a scene chooses between (physics.gravity.method), all with the same
// Plummer softening so their results compare.
using Method = std::variant<DirectSettings, BarnesHutSettings, FmmSettings>;

const char* method_name(const Method& method);

// What the tree methods keep between evaluations; one per simulation (not shared by threads).
struct Workspace {
  std::vector<CellMoments> moments;
  FmmWorkspace fmm;
};

// With block steps the forces of a few active particles are wanted, which the cell-cell method
// cannot give for less than all of them. An fmm scene's active subsets are therefore summed with
// Barnes-Hut's walk for the groups holding them, at an opening angle at least as accurate as the
// fmm's default and cheaper than the cell-cell method even with every particle active (so at
// every active fraction; sim/gravity/README.md has the figures). The full cell-cell method is
// kept for the steps where every particle is active, for its exact momentum conservation.
inline constexpr BarnesHutSettings subset_walk{.theta = 0.7, .quadrupole = true, .group_size = 32};

// Self-gravity of the particles with the chosen method. Arrays in the tree's order (the tree must
// be built over these positions; direct summation ignores it). Adds to `acceleration`,
// overwrites `potential` (per unit mass); with `targets`, only for them (all particles are sources).
GravityStats self_gravity(const Method& method, const tree::Octree& tree,
                          std::span<const Vec3> position, std::span<const double> mass,
                          double softening, double G, std::span<Vec3> acceleration,
                          std::span<double> potential, Workspace& workspace,
                          const ActiveSet* targets = nullptr);

}  // namespace sphlab::gravity
