#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/core/particles.hpp"
#include "sim/run/config.hpp"
#include "sim/scene/scene.hpp"

namespace sphlab {

struct InitialState {
  PhysicsConfig physics;  // with the softening length resolved
  Particles gas;
  std::vector<PointMass> points;
};

// A body that cannot be brought to equilibrium within the relaxation's bounds: the scene's
// set-up is unstable (`sphlab run` reports it and exits with status 3).
class UnstableSetup : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The physics a run of the scene steps with: the scene's, and the gravity softening it implies
// (the factor times the mean initial smoothing length). What build_initial_state() returns with
// the bodies, and what a resumed run needs without building them.
PhysicsConfig run_physics(const Scene& scene);

// Builds every body of a scene: gas spheres from a lattice, each relaxed to hydrostatic
// equilibrium on its own, then placed and set moving; point masses as given; everything moved
// to the centre-of-mass frame if the scene asks. `log` receives one line per stage, and a
// relaxation's progress every few seconds. Throws UnstableSetup for a body that will not settle.
InitialState build_initial_state(const Scene& scene,
                                 const std::function<void(const std::string&)>& log);

}  // namespace sphlab
