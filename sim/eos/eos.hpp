#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <variant>

#include "common/constants.hpp"

namespace sphlab::eos {

struct PressureAndSoundSpeed {
  double pressure;
  double sound_speed;
};

// Polytrope, thesis eq. (35): P = K rho^((n+1)/n), sound speed from eq. (39):
//   c^2 = dP/drho = (n+1)/n K rho^(1/n).
// Barotropic: pressure ignores the internal energy (heat is taken to be radiated away at once).
struct Polytrope {
  double K;  // SI: Pa (kg/m^3)^-(n+1)/n
  double n;  // polytropic index

  PressureAndSoundSpeed operator()(double rho, double /*u*/) const {
    const double gamma = (n + 1.0) / n;
    const double p = K * std::pow(rho, gamma);
    return {p, std::sqrt(gamma * p / rho)};
  }
  // Specific internal energy stored by compression, u = n P / rho (the polytrope's
  // thermal energy), used to start u so that E_int is the body's real internal energy.
  double internal_energy(double rho) const { return n * K * std::pow(rho, 1.0 / n); }
};

// Isothermal gas, the n -> infinity polytrope: P = c_s^2 rho with c_s^2 = k_B T / (mu m_H)
// (thesis eq. 36 with N_A k_B / mu written per particle). Barotropic like the polytrope.
struct Isothermal {
  double sound_speed;  // m/s

  static Isothermal from_temperature(double temperature_K, double mean_molecular_weight) {
    return {std::sqrt(constants::k_B * temperature_K / (mean_molecular_weight * constants::m_H))};
  }
  PressureAndSoundSpeed operator()(double rho, double /*u*/) const {
    return {sound_speed * sound_speed * rho, sound_speed};
  }
  // An isothermal gas stores (3/2) c_s^2 per unit mass for a monatomic gas; we keep 3/2 c_s^2.
  double internal_energy(double /*rho*/) const { return 1.5 * sound_speed * sound_speed; }
};

// Barotropic star-formation EOS (Bate & Burkert 1997, MNRAS 288, 1060): isothermal at low
// density, adiabatic above a critical density, where a collapsing core becomes opaque and keeps
// its heat:
//   P = c_s^2 rho [1 + (rho / rho_crit)^(gamma - 1)],
//   c^2 = dP/drho = c_s^2 [1 + gamma (rho / rho_crit)^(gamma - 1)].
struct Barotropic {
  double sound_speed;       // m/s, the isothermal one
  double critical_density;  // kg/m^3
  double gamma = 5.0 / 3.0;

  PressureAndSoundSpeed operator()(double rho, double /*u*/) const {
    const double stiff = std::pow(rho / critical_density, gamma - 1.0);
    const double c2 = sound_speed * sound_speed;
    return {c2 * rho * (1.0 + stiff), std::sqrt(c2 * (1.0 + gamma * stiff))};
  }
  // As for the isothermal gas, 3/2 c_s^2 at the start.
  double internal_energy(double /*rho*/) const { return 1.5 * sound_speed * sound_speed; }
};

// Ideal gas with adiabatic index gamma: P = (gamma - 1) rho u, c^2 = gamma (gamma - 1) u.
struct IdealGas {
  double gamma;
  PressureAndSoundSpeed operator()(double rho, double u) const {
    const double p = (gamma - 1.0) * rho * std::max(u, 0.0);
    return {p, std::sqrt(gamma * p / rho)};
  }
};

// Wada & Kokubo form, thesis eq. (37):
//   P = (gamma - 1) rho u + C (n/3 + 1 - gamma) rho^(n/3 + 1).
// It is a Mie-Grueneisen EOS with cold energy u_c = C rho^(n/3): P = P_c + (gamma-1) rho (u - u_c)
// with P_c = rho^2 du_c/drho. The sound speed is the isentropic derivative (thesis eq. 38),
//   c^2 = dP/drho|_s = dP/drho|_u + (P / rho^2) dP/du|_rho
//       = (gamma - 1) u + C (n/3 + 1 - gamma)(n/3 + 1) rho^(n/3) + (gamma - 1) P / rho.
struct WadaKokubo {
  double gamma;  // thesis: 1.01
  double C;      // SI: J/kg (kg/m^3)^-(n/3)
  double n;

  double cold_pressure(double rho) const {
    return C * (n / 3.0 + 1.0 - gamma) * std::pow(rho, n / 3.0 + 1.0);
  }
  PressureAndSoundSpeed operator()(double rho, double u) const {
    const double thermal = (gamma - 1.0) * rho * u;
    const double cold = cold_pressure(rho);
    const double p = thermal + cold;
    const double c2 = (gamma - 1.0) * u + cold * (n / 3.0 + 1.0) / rho + (gamma - 1.0) * p / rho;
    return {p, std::sqrt(std::max(c2, 0.0))};
  }
  // The cold (zero-temperature) energy, a body's internal energy before any heating.
  double internal_energy(double rho) const { return C * std::pow(rho, n / 3.0); }
};

using EquationOfState = std::variant<Polytrope, Isothermal, Barotropic, IdealGas, WadaKokubo>;

// Pressure and sound speed for every particle (threaded).
void evaluate(const EquationOfState& eos, std::span<const double> density,
              std::span<const double> internal_energy, std::span<double> pressure,
              std::span<double> sound_speed);
// The same for the particles listed in `indices` only.
void evaluate(const EquationOfState& eos, std::span<const double> density,
              std::span<const double> internal_energy, std::span<double> pressure,
              std::span<double> sound_speed, std::span<const std::uint32_t> indices);

// The internal energy a body of this density starts with (cold / compression energy).
double initial_internal_energy(const EquationOfState& eos, double density, double fallback);

// Whether pressure depends on u (if not, u is evolved for energy accounting only).
bool depends_on_internal_energy(const EquationOfState& eos);

}  // namespace sphlab::eos
