#pragma once

#include <variant>

#include "sim/core/constants.hpp"
#include "sim/eos/eos.hpp"
#include "sim/gravity/gravity.hpp"
#include "sim/hydro/forces.hpp"
#include "sim/smoothing/adaptive_h.hpp"
#include "sim/timestep/global_step.hpp"

namespace sphlab {

// The physics a simulation composes, typed. A scene turns modules on; what is off costs nothing.
struct HydroConfig {
  bool enabled = true;  // pressure forces, density, smoothing lengths
  bool viscosity_enabled = true;
  hydro::Viscosity viscosity;
  smoothing::Settings smoothing;
  kernels::KernelSelection kernels;  // density and pressure-gradient kernels
};

struct GravityConfig {
  bool enabled = true;
  gravity::Method method = gravity::FmmSettings{};
  double softening = 0;  // Plummer softening length, m (one value for every pair; thesis §6.1)
  double G = constants::G;
};

struct BeemanIntegrator {};
using Integrator = std::variant<BeemanIntegrator>;

struct PhysicsConfig {
  HydroConfig hydro;
  eos::EquationOfState eos = eos::Polytrope{1.0, 1.0};
  GravityConfig gravity;
  Integrator integrator = BeemanIntegrator{};
  timestep::Settings timestep;
  int leaf_size = 32;  // particles per octree leaf (neighbour search and gravity share the tree)
  // Relaxation only: a drag a -= v / damping_time that lets a body settle into equilibrium
  // (thesis §9.2, "a dampened integrator"). 0: off.
  double damping_time = 0;
};

}  // namespace sphlab
