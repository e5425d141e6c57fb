#pragma once

namespace sphlab::analytic {

// An isothermal gas, described by its sound speed squared c_s^2 = P / rho = k_B T / (mu m_H)
// (m^2/s^2), so that no formula below has to guess the units of a temperature or a molecular
// weight.
struct IsothermalGas {
  double sound_speed_squared;

  static IsothermalGas from_sound_speed(double sound_speed) { return {sound_speed * sound_speed}; }
  // T in kelvin, mu the mean mass per particle in units of the hydrogen-atom mass m_H (2.33 for
  // molecular gas with cosmic helium). The thesis writes the same quantity R_g T / mu with R_g in
  // J/(mol K) and mu the molar mass in kg/mol: mu_molar = mu m_H N_A (mu m_H N_A = 1.00784e-3 mu
  // kg/mol, so taking mu_molar = mu g/mol instead is 0.8 % off in c_s^2).
  static IsothermalGas from_temperature(double temperature, double mean_molecular_weight);
};

// The Jeans mass as the thesis gives it, eq. (63) (from Bodenheimer et al. 2007):
//   M_J = (5 R_g T / (2 G mu))^(3/2) (4 pi rho / 3)^(-1/2)
//       = (5 c_s^2 / (2 G))^(3/2) (4 pi rho / 3)^(-1/2).
double jeans_mass_thesis(const IsothermalGas& gas, double density, double G);

// The Jeans mass of a uniform isothermal sphere from the virial theorem (Carroll & Ostlie,
// An Introduction to Modern Astrophysics, 2nd ed., §12.2): it collapses when
// 2K + W < 0 with K = (3/2) M c_s^2 and W = -(3/5) G M^2 / R, i.e. M > 5 c_s^2 R / G, and with
// R = (3 M / (4 pi rho))^(1/3):
//   M_J = (5 c_s^2 / G)^(3/2) (3 / (4 pi rho))^(1/2).
// Exactly 2^(3/2) = 2.83 times eq. (63): the thesis's form has the 2 inside the bracket.
double jeans_mass_virial(const IsothermalGas& gas, double density, double G);

// The radius of the uniform sphere that holds the virial Jeans mass (Carroll & Ostlie §12.2):
//   R_J = (15 c_s^2 / (4 pi G rho))^(1/2).
double jeans_radius_virial(const IsothermalGas& gas, double density, double G);

// Jeans's (1902) length from the dispersion relation of sound waves in a self-gravitating
// uniform medium, omega^2 = c_s^2 k^2 - 4 pi G rho (Binney & Tremaine, Galactic Dynamics, 2nd ed.,
// ch. 5): perturbations longer than lambda_J = 2 pi / k_J grow,
//   lambda_J = (pi c_s^2 / (G rho))^(1/2).
double jeans_length(const IsothermalGas& gas, double density, double G);

// The radius of a uniform sphere of the given mass and density: (3 M / (4 pi rho))^(1/3).
double uniform_sphere_radius(double mass, double density);

}  // namespace sphlab::analytic
