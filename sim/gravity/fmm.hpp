#pragma once

#include <memory>
#include <span>

#include "sim/core/vec.hpp"
#include "sim/gravity/barnes_hut.hpp"
#include "sim/gravity/multipoles.hpp"
#include "sim/tree/octree.hpp"

namespace sphlab::gravity {

struct FmmSettings {
  // Accuracy parameter theta_0. Cells A and B interact as wholes when
  //   (r_max(A) + r_max(B)) / min(theta(M_A), theta(M_B)) < |z_A - z_B|,
  // r_max being a cell's largest particle distance from its centre of mass z, with the
  // mass-dependent opening angle of Dehnen (2002, eq. 13), the heavier cell's deciding,
  //   theta^5 / (1 - theta)^2 = theta_0^5 / (1 - theta_0)^2 (M / M_total)^(-1/3):
  // theta_0 for a cell holding all the mass, larger for lighter cells, so the errors from the
  // few massive cells, which dominate every particle's force, stay small while the many light
  // ones are cheap. Smaller theta_0: more accurate and slower. The default is about the
  // largest that keeps the rms relative force error of a Plummer sphere of 10^6 particles
  // within 1.4e-3 (sim/gravity/README.md).
  double theta = 0.34;
  // Pairs of cells with N_A N_B at most this that fail the criterion are summed directly
  // instead of being split further (cheaper than several cell-cell terms).
  unsigned direct_pair_limit = 512;
};

// Memory an evaluation reuses from the last one: the threads' accumulators (allocating tens of
// megabytes afresh each time costs more in page faults than the walk saves).
class FmmWorkspace {
 public:
  FmmWorkspace();
  ~FmmWorkspace();
  FmmWorkspace(FmmWorkspace&&) noexcept;
  FmmWorkspace& operator=(FmmWorkspace&&) noexcept;

  struct Buffers;
  Buffers& buffers() { return *buffers_; }

 private:
  std::unique_ptr<Buffers> buffers_;
};

// Dehnen's (2000, 2002) cell-cell method: a dual walk of the octree in which every interaction
// between two cells is mutual, each receiving a Taylor expansion of the other's potential to
// third order about its centre of mass (quadrupole sources; see multipoles.hpp). The expansions
// are passed down the tree and evaluated at the particles; near pairs are summed directly, each
// pair once for both particles. Every term acts equally and oppositely on the two sides, so
// total linear momentum is conserved to round-off (unlike Barnes-Hut, thesis §10.4).
// Threads walk separate parts of the interaction and accumulate privately; the sums are added
// at the end. Arrays in tree order; adds to `acceleration`, overwrites `potential`.
GravityStats fmm_gravity(const tree::Octree& tree, std::span<const CellMoments> moments,
                         std::span<const Vec3> position, std::span<const double> mass,
                         const FmmSettings& settings, double softening, double G,
                         std::span<Vec3> acceleration, std::span<double> potential,
                         FmmWorkspace& workspace);

}  // namespace sphlab::gravity
