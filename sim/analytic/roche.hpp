#pragma once

namespace sphlab::analytic {

// The Roche limit: the orbital distance inside which a satellite held together by its own gravity
// alone is torn apart by the planet's tides (thesis §9.3). In terms of the densities,
//   d = c R_p (rho_p / rho_m)^(1/3),
// and, with M = (4 pi / 3) rho R^3 for both bodies, equivalently in terms of the masses and the
// satellite's radius,
//   d = c R_m (M_p / M_m)^(1/3) = (c / 2^(1/3)) R_m (2 M_p / M_m)^(1/3).
enum class RocheSatellite {
  // A rigid sphere, c = 2^(1/3) = 1.26: self-gravity at the sub-planet point, G M_m / R_m^2,
  // equals the tidal pull 2 G M_p R_m / d^3, so d = R_m (2 M_p / M_m)^(1/3) (Shu, The Physical
  // Universe, 1982, p. 431). Tidal deformation and the centrifugal term are ignored.
  rigid,
  // A fluid satellite, c = 2.44: Roche's (1848) approximate result for a homogeneous fluid moon,
  // the form the thesis and scenes/roche.toml use; mass form d = 1.94 R_m (2 M_p / M_m)^(1/3).
  fluid,
  // The exact limit of a homogeneous incompressible satellite in synchronous rotation, the
  // tip of the sequence of Roche ellipsoids, Omega^2 / (pi G rho_m) = 0.0901 with
  // Omega^2 = G M_p / d^3: c = (4 / (3 x 0.0901))^(1/3) = 2.455 (Chandrasekhar, Ellipsoidal Figures
  // of Equilibrium, 1969, ch. 8); mass form d = 1.95 R_m (2 M_p / M_m)^(1/3).
  incompressible_synchronous,
};
// Which applies to a fluid moon that is an n = 1 polytrope: the fluid forms, but both assume a
// homogeneous satellite. A centrally condensed one (n = 1 has rho_c / rho_mean = pi^2 / 3 = 3.3)
// resists deformation less, since its stretched low-density envelope adds little self-gravity; in
// the extreme of a point-like core it sheds mass as soon as it fills its Roche lobe, at
// d = 2.04 R_m (M_p / M_m)^(1/3), the small-mass-ratio limit of Eggleton's (1983, ApJ 268, 368)
// Roche-lobe radius 0.49 q^(1/3) d.
// A compressible polytrope is expected between the two (compressible Roche ellipsoids: Lai,
// Rasio & Shapiro 1993, ApJS 88, 205), so a validation case should expect break-up somewhat
// inside the fluid limit's 2.44, not exactly at it.

// c for each kind of satellite.
double roche_coefficient(RocheSatellite satellite);

// d = c R_p (rho_p / rho_m)^(1/3).
double roche_limit(RocheSatellite satellite, double planet_radius, double planet_density,
                   double satellite_density);

// d = c R_m (M_p / M_m)^(1/3).
double roche_limit_from_masses(RocheSatellite satellite, double satellite_radius,
                               double planet_mass, double satellite_mass);

}  // namespace sphlab::analytic

namespace sphlab::analytic {

// Eggleton's (1983, ApJ 268, 368) fit to the volume-equivalent radius of the Roche lobe of a body
// of mass M_2 orbiting M_1 at separation a, q = M_2 / M_1 (accurate to 1 % for all q):
//   r_L / a = 0.49 q^(2/3) / (0.6 q^(2/3) + ln(1 + q^(1/3))).
double roche_lobe_radius(double mass_ratio, double separation);

// The separation at which a satellite of radius R fills its Roche lobe: R / (r_L / a).
double roche_lobe_filling_distance(double satellite_radius, double planet_mass,
                                   double satellite_mass);

}  // namespace sphlab::analytic
