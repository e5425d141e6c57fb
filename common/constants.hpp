#pragma once

// Physical constants in SI units (CODATA 2018; IAU 2015 nominal values for the astronomical ones).
// The simulation works in SI throughout; scene files may use other units (see scene/units.hpp).
namespace sphlab::constants {

inline constexpr double G = 6.67430e-11;             // m^3 kg^-1 s^-2
inline constexpr double k_B = 1.380649e-23;          // J/K
inline constexpr double N_A = 6.02214076e23;         // 1/mol
inline constexpr double R_gas = k_B * N_A;           // J/(mol K), molar gas constant
inline constexpr double m_H = 1.6735575e-27;         // kg, hydrogen atom
inline constexpr double pi = 3.14159265358979323846;

inline constexpr double M_sun = 1.98840987e30;       // kg (GM_sun / G)
inline constexpr double M_earth = 5.97216787e24;     // kg (GM_earth / G)
inline constexpr double M_moon = 7.342e22;           // kg
inline constexpr double R_earth = 6.3781e6;          // m, equatorial
inline constexpr double R_moon = 1.7374e6;           // m, mean
inline constexpr double AU = 1.495978707e11;         // m
inline constexpr double parsec = 3.0856775814913673e16;  // m
inline constexpr double year = 365.25 * 86400.0;     // s, Julian year

}  // namespace sphlab::constants
