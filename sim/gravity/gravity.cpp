#include "sim/gravity/gravity.hpp"

#include "sim/gravity/direct.hpp"
#include "sim/gravity/multipoles.hpp"

namespace sphlab::gravity {

const char* method_name(const Method& method) {
  struct Name {
    const char* operator()(const DirectSettings&) const { return "direct"; }
    const char* operator()(const BarnesHutSettings&) const { return "barnes-hut"; }
    const char* operator()(const FmmSettings&) const { return "fmm"; }
  };
  return std::visit(Name{}, method);
}

GravityStats self_gravity(const Method& method, const tree::Octree& tree,
                          std::span<const Vec3> position, std::span<const double> mass,
                          double softening, double G, std::span<Vec3> acceleration,
                          std::span<double> potential, Workspace& workspace,
                          const ActiveSet* targets) {
  if (targets && targets->is_all()) targets = nullptr;
  struct Dispatch {
    const tree::Octree& tree;
    std::span<const Vec3> position;
    std::span<const double> mass;
    double softening, G;
    std::span<Vec3> acceleration;
    std::span<double> potential;
    Workspace& workspace;
    const ActiveSet* targets;

    GravityStats operator()(const DirectSettings&) const {
      direct_gravity(position, mass, softening, G, acceleration, potential, targets);
      return {static_cast<double>(position.size()) - 1.0};
    }
    GravityStats operator()(const BarnesHutSettings& settings) const {
      compute_moments(tree, position, mass, workspace.moments);
      return barnes_hut_gravity(tree, workspace.moments, position, mass, settings, softening, G,
                                acceleration, potential, targets);
    }
    GravityStats operator()(const FmmSettings& settings) const {
      if (targets) return (*this)(subset_walk);
      compute_moments(tree, position, mass, workspace.moments);
      return fmm_gravity(tree, workspace.moments, position, mass, settings, softening, G,
                         acceleration, potential, workspace.fmm);
    }
  };
  return std::visit(
      Dispatch{tree, position, mass, softening, G, acceleration, potential, workspace, targets},
      method);
}

}  // namespace sphlab::gravity
