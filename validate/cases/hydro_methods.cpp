#include "validate/cases/hydro_methods.hpp"

namespace sphlab::validation {

namespace {

// Morris & Monaghan (1997): alpha between 0.1 and the thesis's 1, decaying over tau = h / (0.2 c)
// (their ell = 0.1 with their h, half the support radius; sim/hydro/viscosity_switch.hpp).
hydro::ViscositySwitch morris_monaghan_switch() {
  return {hydro::SwitchKind::morris_monaghan, 0.1, 1.0, 0.2};
}

}  // namespace

HydroMethod thesis_hydro_method() {
  HydroMethod m{"thesis", "thesis: poly6/spiky, constant alpha", {}};
  m.hydro.kernels = {kernels::KernelName::poly6, kernels::KernelName::spiky};
  m.hydro.smoothing.target_neighbours = 57;
  return m;
}

HydroMethod cubic_switch_hydro_method() {
  HydroMethod m{"cubic_switch", "M4 cubic spline + viscosity switch", {}};
  m.hydro.kernels = {kernels::KernelName::cubic_spline, kernels::KernelName::cubic_spline};
  m.hydro.smoothing.target_neighbours = 57;
  m.hydro.viscosity_switch = morris_monaghan_switch();
  return m;
}

HydroMethod modern_hydro_method() {
  HydroMethod m{"modern", "Wendland C4 + grad-h + switch + conductivity + reconstruction", {}};
  m.hydro.kernels = {kernels::KernelName::wendland_c4, kernels::KernelName::wendland_c4};
  m.hydro.smoothing.target_neighbours = 200;  // Dehnen & Aly (2012), the README's kernel table
  m.hydro.formulation = hydro::Formulation::grad_h;  // h from the density (hydro/grad_h.hpp)
  m.hydro.viscosity_switch = morris_monaghan_switch();
  m.hydro.conductivity = 1.0;  // Price (2008)'s alpha_u
  // mu_ij from velocities reconstructed to each pair's midpoint (Frontiere et al. 2017; Rosswog
  // 2020): the switch's alpha then acts on what a linear fit of the flow does not explain.
  m.hydro.viscosity.reconstruct_velocity = true;
  return m;
}

HydroMethod modern_without_conductivity() {
  HydroMethod m = modern_hydro_method();
  m.name = "modern_no_conductivity";
  m.label = "Wendland C4 + grad-h + switch + reconstruction, no conductivity";
  m.hydro.conductivity = 0;
  return m;
}

std::vector<HydroMethod> compared_hydro_methods() {
  return {thesis_hydro_method(), cubic_switch_hydro_method(), modern_hydro_method()};
}

}  // namespace sphlab::validation
