// The analytic references: Lane-Emden and polytropes, Jeans mass, free fall and homologous
// collapse, Roche limits, kernel integrals, orbital time scales.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/constants.hpp"
#include "sim/analytic/collapse.hpp"
#include "sim/analytic/jeans.hpp"
#include "sim/analytic/kernel_integrals.hpp"
#include "sim/analytic/lane_emden.hpp"
#include "sim/analytic/roche.hpp"
#include "sim/analytic/timescales.hpp"

namespace sphlab::analytic {
namespace {

using constants::pi;
constexpr double G = 6.67430e-11;

// Tabulated Lane-Emden constants (Chandrasekhar 1939, table 4) are given to 6 significant digits:
// half a unit in the last place.
constexpr double table_half_ulp_xi = 5e-6;

TEST(LaneEmden, MatchesClosedFormForN1) {
  // Integrator tolerance 1e-13 per step and O(h^4) ~ 1e-12 Hermite interpolation: 1e-8 (the
  // requirement) has four orders of margin, and would catch any error in the equation itself.
  const LaneEmden solution(1);
  for (double xi = 0; xi <= pi; xi += 0.01) {
    EXPECT_NEAR(solution.theta(xi), lane_emden_n1(xi), 1e-8) << xi;
    const double slope = xi == 0 ? 0 : (xi * std::cos(xi) - std::sin(xi)) / (xi * xi);
    EXPECT_NEAR(solution.dtheta(xi), slope, 1e-8) << xi;
  }
}

TEST(LaneEmden, MatchesClosedFormForN5) {
  // n = 5 has no surface: tabulated to xi_max = 10. Same tolerance and reason as n = 1.
  const LaneEmden solution(5, 10);
  EXPECT_FALSE(solution.has_surface());
  for (double xi = 0; xi <= 10; xi += 0.01)
    EXPECT_NEAR(solution.theta(xi), lane_emden_n5(xi), 1e-8) << xi;
  EXPECT_THROW(solution.first_zero(), std::logic_error);
  EXPECT_THROW(solution.theta(10.5), std::domain_error);
}

TEST(LaneEmden, MatchesParabolaForN0) {
  // theta_0 = 1 - xi^2/6, xi_1 = sqrt(6); the Newton refinement converges to 1e-14 relative.
  const LaneEmden solution(0);
  EXPECT_NEAR(solution.first_zero(), std::sqrt(6.0), 1e-12);
  for (double xi = 0; xi < std::sqrt(6.0); xi += 0.01)
    EXPECT_NEAR(solution.theta(xi), 1 - xi * xi / 6, 1e-10) << xi;
}

TEST(LaneEmden, FirstZeroMatchesTable) {
  EXPECT_NEAR(LaneEmden(1).first_zero(), pi, 1e-10);  // closed form: integrator tolerance
  EXPECT_NEAR(LaneEmden(1.5).first_zero(), 3.65375, table_half_ulp_xi);
  EXPECT_NEAR(LaneEmden(3).first_zero(), 6.89685, table_half_ulp_xi);
}

TEST(LaneEmden, MassConstantMatchesTable) {
  // omega_n = -xi_1^2 theta'(xi_1); the table's 6 digits again.
  EXPECT_NEAR(LaneEmden(1).mass_constant(), pi, 1e-10);
  EXPECT_NEAR(LaneEmden(1.5).mass_constant(), 2.71406, 5e-6);
  EXPECT_NEAR(LaneEmden(3).mass_constant(), 2.01824, 5e-6);
}

TEST(LaneEmden, CentralToMeanDensityMatchesTable) {
  EXPECT_NEAR(LaneEmden(1).central_to_mean_density(), pi * pi / 3, 1e-9);
  EXPECT_NEAR(LaneEmden(3).central_to_mean_density(), 54.1825, 5e-5);  // 6 digits
}

TEST(LaneEmden, MassFractionRisesFromZeroToOne) {
  const LaneEmden solution(1.5);
  double previous = 0;
  EXPECT_EQ(solution.mass_fraction(0), 0);
  for (double xi = 0.05; xi < solution.first_zero(); xi += 0.05) {
    const double fraction = solution.mass_fraction(xi);
    EXPECT_GT(fraction, previous) << xi;
    previous = fraction;
  }
  EXPECT_EQ(solution.mass_fraction(solution.first_zero()), 1);
}

TEST(LaneEmden, RejectsIndexWithoutSurfaceOrNegative) {
  EXPECT_THROW(LaneEmden(-0.5), std::invalid_argument);
  EXPECT_THROW(LaneEmden(5), std::invalid_argument);  // no surface and no xi_max
  EXPECT_THROW(polytrope_from_radius(0, 1, 1, G), std::invalid_argument);
}

// A Moon-like body: the scale of the Roche scene.
constexpr double moon_mass = 7.342e22, moon_radius = 1.7374e6;

TEST(Polytrope, RadiusAndKRoundTrip) {
  // polytrope_from_K inverts polytrope_from_radius algebraically from the same omega_n and
  // xi_1: only round-off (~1e-15 per operation, a few dozen of them) separates the two.
  for (double n : {0.5, 1.0, 1.5, 2.5, 4.0}) {
    const Polytrope from_radius = polytrope_from_radius(n, moon_mass, moon_radius, G);
    const Polytrope from_K = polytrope_from_K(n, moon_mass, from_radius.K, G);
    EXPECT_NEAR(from_K.radius / moon_radius, 1, 1e-12) << n;
    EXPECT_NEAR(from_K.central_density / from_radius.central_density, 1, 1e-12) << n;
  }
  EXPECT_THROW(polytrope_from_K(3, moon_mass, 1e10, G), std::invalid_argument);
}

TEST(Polytrope, N1RadiusDependsOnlyOnK) {
  // n = 1: a^2 = K / (2 pi G), R = pi a for any mass (Chandrasekhar 1939, ch. IV).
  const double K = polytrope_from_radius(1, moon_mass, moon_radius, G).K;
  EXPECT_NEAR(pi * std::sqrt(K / (2 * pi * G)) / moon_radius, 1, 1e-12);
  EXPECT_NEAR(polytrope_from_K(1, 10 * moon_mass, K, G).radius / moon_radius, 1, 1e-12);
}

TEST(Polytrope, CentralDensityMatchesMeanDensityRatio) {
  const Polytrope star = polytrope_from_radius(1, moon_mass, moon_radius, G);
  const PolytropeProfile profile(star);
  // rho_c / rho_mean = pi^2 / 3 for n = 1; one division of round-off apart.
  EXPECT_NEAR(star.central_density / profile.mean_density(), pi * pi / 3, 1e-12);
}

TEST(PolytropeProfile, MatchesClosedFormForN1) {
  // rho = rho_c sin(x) / x with x = pi r / R: the Lane-Emden tolerance above, relative to rho_c.
  const PolytropeProfile profile(polytrope_from_radius(1, moon_mass, moon_radius, G));
  const double rho_c = profile.star().central_density;
  for (double q = 0; q <= 1.2; q += 0.05) {
    const double expected = q >= 1 ? 0 : rho_c * lane_emden_n1(pi * q);
    EXPECT_NEAR(profile.density(q * moon_radius), expected, 1e-8 * rho_c) << q;
  }
}

TEST(PolytropeProfile, EnclosedMassGrowsByShellMass) {
  // dM/dr = 4 pi r^2 rho by a central difference of step 1e-5 R: truncation ~1e-10 relative,
  // round-off ~1e-16 / 1e-5; 1e-7 relative leaves margin for the interpolation's slope error.
  const PolytropeProfile profile(polytrope_from_radius(1.5, moon_mass, moon_radius, G));
  const double delta = 1e-5 * moon_radius;
  for (double q : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    const double r = q * moon_radius;
    const double slope =
        (profile.enclosed_mass(r + delta) - profile.enclosed_mass(r - delta)) / (2 * delta);
    const double shell = 4 * pi * r * r * profile.density(r);
    EXPECT_NEAR(slope / shell, 1, 1e-7) << q;
  }
  EXPECT_EQ(profile.enclosed_mass(moon_radius), moon_mass);
  EXPECT_EQ(profile.enclosed_mass(2 * moon_radius), moon_mass);
}

TEST(PolytropeProfile, IsInHydrostaticEquilibrium) {
  // Thesis eq. (62), dP/dr = -G M(r) rho / r^2, by a central difference (as above).
  const PolytropeProfile profile(polytrope_from_radius(1.5, moon_mass, moon_radius, G));
  const double delta = 1e-5 * moon_radius;
  for (double q : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    const double r = q * moon_radius;
    const double gradient =
        (profile.pressure(r + delta) - profile.pressure(r - delta)) / (2 * delta);
    const double gravity = -G * profile.enclosed_mass(r) * profile.density(r) / (r * r);
    EXPECT_NEAR(gradient / gravity, 1, 1e-7) << q;
  }
}

// A dense molecular-cloud core: T = 10 K, mu = 2.33, rho = 1e-17 kg/m^3.
const IsothermalGas cold_core = IsothermalGas::from_temperature(10, 2.33);
constexpr double core_density = 1e-17;

TEST(Jeans, SoundSpeedFromTemperature) {
  // c_s^2 = k_B T / (mu m_H) = 1.380649e-22 / (2.33 x 1.6735575e-27) = 35406.80 m^2/s^2 by hand.
  EXPECT_NEAR(cold_core.sound_speed_squared, 35406.80, 0.01);
  EXPECT_EQ(IsothermalGas::from_sound_speed(188.0).sound_speed_squared, 188.0 * 188.0);
}

TEST(Jeans, ThesisAndVirialFormsDifferByTwoToTheThreeHalves) {
  // The same quantities through different pow/sqrt orderings: round-off only.
  for (double density : {1e-20, 1e-17, 1e-10})
    EXPECT_NEAR(jeans_mass_virial(cold_core, density, G) / jeans_mass_thesis(cold_core, density, G),
                std::pow(2.0, 1.5), 1e-13);
}

TEST(Jeans, VirialMassIsInVirialBalance) {
  // At M_J with R = R_J: 2K + W = 3 M c_s^2 - (3/5) G M^2 / R = 0 (round-off, relative to 2K).
  const double M = jeans_mass_virial(cold_core, core_density, G);
  const double R = jeans_radius_virial(cold_core, core_density, G);
  EXPECT_NEAR(R / uniform_sphere_radius(M, core_density), 1, 1e-13);
  const double two_K = 3 * M * cold_core.sound_speed_squared;
  EXPECT_NEAR((two_K - 0.6 * G * M * M / R) / two_K, 0, 1e-13);
}

TEST(Jeans, NumbersForADenseCore) {
  // By hand from c_s^2 above: (5 c_s^2 / G)^(3/2) (3 / (4 pi rho))^(1/2) = 2.11073e31 kg
  // (10.6 M_sun); lambda_J = (pi c_s^2 / (G rho))^(1/2) = 1.29097e16 m (0.42 pc). Six digits.
  EXPECT_NEAR(jeans_mass_virial(cold_core, core_density, G) / 2.11073e31, 1, 5e-6);
  EXPECT_NEAR(jeans_length(cold_core, core_density, G) / 1.29097e16, 1, 5e-6);
  // lambda_J / R_J = (4 pi^2 / 15)^(1/2): both scale as (c_s^2 / (G rho))^(1/2).
  EXPECT_NEAR(
      jeans_length(cold_core, core_density, G) / jeans_radius_virial(cold_core, core_density, G),
      2 * pi / std::sqrt(15.0), 1e-13);
}

TEST(FreeFall, TimeForADenseCore) {
  // By hand: (3 pi / 32) / (G x 1e-17) = 4.41281e26 s^2, t_ff = 2.10067e13 s (0.666 Myr).
  EXPECT_NEAR(free_fall_time(core_density, G) / 2.10067e13, 1, 5e-6);
  const double t = free_fall_time(core_density, G);
  EXPECT_NEAR(t * t * G * core_density, 3 * pi / 32, 1e-15);
}

TEST(FreeFall, IsAFixedMultipleOfTheDynamicalTime) {
  // Uniform sphere: t_ff = (pi / (2 sqrt 2)) (R^3 / (G M))^(1/2), round-off apart.
  const double M = moon_mass, R = moon_radius;
  const double rho = M / (4.0 / 3.0 * pi * R * R * R);
  EXPECT_NEAR(free_fall_time(rho, G) / dynamical_time(R, M, G), pi / (2 * std::sqrt(2.0)), 1e-14);
}

TEST(HomologousCollapse, StartsAtRestAndEndsAtTheCentre) {
  EXPECT_EQ(collapse_radius_fraction(0), 1);
  EXPECT_EQ(collapse_radius_fraction(1), 0);
  EXPECT_EQ(collapse_velocity_fraction(0), 0);
  EXPECT_EQ(collapse_velocity_fraction(1), -std::numeric_limits<double>::infinity());
  // The one-sided difference at the start is the mean speed over [0, tau] = -(pi^2/16) tau.
  const double tau = 1e-6;
  EXPECT_NEAR((collapse_radius_fraction(tau) - 1) / tau, 0, 1e-5);
  EXPECT_THROW(collapse_radius_fraction(-1e-9), std::domain_error);
  EXPECT_THROW(collapse_radius_fraction(1 + 1e-9), std::domain_error);
}

TEST(HomologousCollapse, InvertsTheParametricSolution) {
  // tau(beta) forward, R(tau) back to cos^2 beta: the Brent solver's 1e-14 relative in gamma.
  for (double beta = 0.05; beta < 0.5 * pi; beta += 0.05) {
    const double tau = (2 / pi) * (beta + std::sin(beta) * std::cos(beta));
    EXPECT_NEAR(collapse_radius_fraction(tau), std::cos(beta) * std::cos(beta), 1e-13) << beta;
  }
}

TEST(HomologousCollapse, TimeOfARadiusInvertsTheRadiusOfATime) {
  // Round trip through the Brent solver (1e-14 relative in gamma); the ends exactly.
  for (double tau = 0.05; tau < 1; tau += 0.05)
    EXPECT_NEAR(collapse_time_fraction(collapse_radius_fraction(tau)), tau, 1e-10) << tau;
  EXPECT_EQ(collapse_time_fraction(1), 0);
  EXPECT_NEAR(collapse_time_fraction(0), 1, 1e-15);
  // Half the radius at 0.818 t_ff (beta = pi/4: (2/pi)(pi/4 + 1/2)).
  EXPECT_NEAR(collapse_time_fraction(0.5), 0.5 + 1 / pi, 1e-15);
  EXPECT_THROW(collapse_time_fraction(1 + 1e-9), std::domain_error);
}

TEST(HomologousCollapse, MatchesSmallTimeExpansion) {
  // With s = (pi/4) t/t_ff, inverting t/t_ff = (2/pi)(beta + sin beta cos beta) in series gives
  // beta = s + s^3/3 + 4 s^5/15 and R/R0 = cos^2 beta = 1 - s^2 - s^4/3 - 11 s^6/45 + O(s^8); the
  // leading term is R/R0 = 1 - (pi^2/8)(t/t_ff)^2 / 2, i.e. d^2R/dt^2 = -G M / R0^2. The s^8
  // coefficient is -0.234 (evaluated numerically), so s^8 bounds the remainder.
  for (double tau : {1e-3, 1e-2, 0.05, 0.1, 0.2}) {
    const double s = 0.25 * pi * tau, s2 = s * s;
    const double series = 1 - s2 - s2 * s2 / 3 - 11 * s2 * s2 * s2 / 45;
    EXPECT_NEAR(collapse_radius_fraction(tau), series, s2 * s2 * s2 * s2 + 1e-14) << tau;
    EXPECT_NEAR(collapse_radius_fraction(tau), 1 - pi * pi / 16 * tau * tau, s2 * s2) << tau;
  }
}

TEST(HomologousCollapse, ConservesEnergy) {
  // v^2 = 2 G M (1/R - 1/R0), in units of R0 / t_ff: v^2 = (pi^2 / 4)(1/x - 1), x = R/R0.
  for (double tau = 0.05; tau < 1; tau += 0.05) {
    const double x = collapse_radius_fraction(tau), v = collapse_velocity_fraction(tau);
    EXPECT_NEAR(v * v / (pi * pi / 4 * (1 / x - 1)), 1, 1e-12) << tau;
  }
}

TEST(HomologousCollapse, ApproachesTheCentreAsACubeRoot) {
  // gamma - sin gamma cos gamma = (2/3) gamma^3 (1 - gamma^2 / 5 + ...) near the end, so
  // R/R0 -> (3 pi (1 - tau) / 4)^(2/3) with a relative correction O(gamma^2) ~ 1e-6 here.
  const double remaining = 1e-9;
  const double expected = std::pow(3 * pi * remaining / 4, 2.0 / 3.0);
  EXPECT_NEAR(collapse_radius_fraction(1 - remaining) / expected, 1, 1e-5);
}

TEST(Roche, CoefficientsAreTheQuotedOnes) {
  EXPECT_NEAR(roche_coefficient(RocheSatellite::rigid), 1.26, 0.005);  // 2^(1/3), to 2 decimals
  EXPECT_EQ(roche_coefficient(RocheSatellite::fluid), 2.44);
  // (4 / (3 x 0.0901))^(1/3) from Chandrasekhar's Omega^2 / (pi G rho) = 0.0901 (3 digits).
  EXPECT_NEAR(roche_coefficient(RocheSatellite::incompressible_synchronous),
              std::cbrt(4 / (3 * 0.0901)), 5e-4);
}

TEST(Roche, MassAndDensityFormsAgree) {
  // For uniform spheres the two forms are the same number (round-off).
  const double planet_radius = 6.3781e6, planet_mass = 5.97216787e24;
  const auto density = [](double mass, double radius) {
    return mass / (4.0 / 3.0 * pi * radius * radius * radius);
  };
  for (auto kind :
       {RocheSatellite::rigid, RocheSatellite::fluid, RocheSatellite::incompressible_synchronous}) {
    const double by_density = roche_limit(kind, planet_radius, density(planet_mass, planet_radius),
                                          density(moon_mass, moon_radius));
    const double by_mass = roche_limit_from_masses(kind, moon_radius, planet_mass, moon_mass);
    EXPECT_NEAR(by_mass / by_density, 1, 1e-14);
  }
  // The rigid form is exactly d = R_m (2 M_p / M_m)^(1/3).
  EXPECT_NEAR(roche_limit_from_masses(RocheSatellite::rigid, moon_radius, planet_mass, moon_mass),
              moon_radius * std::cbrt(2 * planet_mass / moon_mass), 1e-6);
  // scenes/roche.toml quotes 18,400 km for the fluid limit of the Moon about the Earth (3 digits).
  EXPECT_NEAR(roche_limit_from_masses(RocheSatellite::fluid, moon_radius, planet_mass, moon_mass),
              18.4e6, 0.05e6);
}

// The thesis's kernels, eq. (22)-(24), written out here rather than taken from sim/.
double poly6(double r, double h) {
  return r >= h ? 0 : 315 / (64 * pi * std::pow(h, 9)) * std::pow(h * h - r * r, 3);
}
double poly6_gradient(double r, double h) {
  return r >= h ? 0 : -6 * r * 315 / (64 * pi * std::pow(h, 9)) * std::pow(h * h - r * r, 2);
}
double spiky(double r, double h) {
  return r >= h ? 0 : 15 / (pi * std::pow(h, 6)) * std::pow(h - r, 3);
}
double spiky_gradient(double r, double h) {
  return r >= h ? 0 : -45 / (pi * std::pow(h, 6)) * (h - r) * (h - r);
}

// Quadrature of polynomials (and their products with sqrt at the column chord) by CQUAD at
// 1e-11 relative: 1e-10 bounds the result for single integrals, 1e-9 for the nested one.
TEST(KernelIntegrals, ThesisKernelsAreNormalised) {
  for (double h : {1e-3, 1.0, 4.2e5}) {
    EXPECT_NEAR(kernel_volume_integral(poly6, h), 1, 1e-10) << h;
    EXPECT_NEAR(kernel_volume_integral(spiky, h), 1, 1e-10) << h;
  }
  // Twice a kernel integrates to two: the check detects a wrong normalisation.
  EXPECT_NEAR(kernel_volume_integral([](double r, double h) { return 2 * poly6(r, h); }, 1), 2,
              1e-10);
}

TEST(KernelIntegrals, GradientMomentIsMinusOne) {
  for (double h : {1e-3, 1.0, 4.2e5}) {
    EXPECT_NEAR(kernel_gradient_moment(poly6_gradient, h), -1, 1e-10) << h;
    EXPECT_NEAR(kernel_gradient_moment(spiky_gradient, h), -1, 1e-10) << h;
  }
  // A gradient with the spiky's prefactor 15 instead of 45 (the kernel's own) fails by 3x.
  const auto wrong = [](double r, double h) { return spiky_gradient(r, h) / 3; };
  EXPECT_NEAR(kernel_gradient_moment(wrong, 1), -1.0 / 3, 1e-10);
}

TEST(KernelIntegrals, GradientNormMatchesClosedForms) {
  // 8 pi int r W dr: 6/h for spiky and 315/(64 h) for poly6, by hand.
  const double h = 0.7;
  EXPECT_NEAR(kernel_gradient_norm_integral(spiky_gradient, h) * h, 6, 1e-9);
  EXPECT_NEAR(kernel_gradient_norm_from_kernel(spiky, h) * h, 6, 1e-9);
  EXPECT_NEAR(kernel_gradient_norm_integral(poly6_gradient, h) * h, 315.0 / 64, 1e-9);
  EXPECT_NEAR(kernel_gradient_norm_from_kernel(poly6, h) * h, 315.0 / 64, 1e-9);
}

TEST(KernelIntegrals, ColumnOfPoly6MatchesClosedForm) {
  // Sigma(R) = 9 / (2 pi h^9) (h^2 - R^2)^(7/2), by hand from eq. (22).
  const double h = 2.0;
  for (double q = 0; q <= 1.1; q += 0.1) {
    const double R = q * h;
    const double expected =
        q >= 1 ? 0 : 9 / (2 * pi * std::pow(h, 9)) * std::pow(h * h - R * R, 3.5);
    EXPECT_NEAR(kernel_column_integral(poly6, R, h), expected, 1e-10 * 9 / (2 * pi * h * h)) << q;
  }
}

TEST(KernelIntegrals, ColumnKernelsAreNormalisedInTwoDimensions) {
  for (double h : {1e-3, 1.0, 4.2e5}) {
    EXPECT_NEAR(kernel_column_area_integral(poly6, h), 1, 1e-9) << h;
    EXPECT_NEAR(kernel_column_area_integral(spiky, h), 1, 1e-9) << h;
  }
}

TEST(Orbits, SiderealMonthFromKeplersThirdLaw) {
  // a = 384,400 km about M_earth + M_moon: 27.28 d against the observed 27.32 d; the real orbit
  // is eccentric and perturbed by the Sun, which moves it by a few 0.1 %: 0.5 % tolerance.
  const double period = circular_orbit_period(3.844e8, 5.97216787e24 + moon_mass, G);
  EXPECT_NEAR(period / (27.32166 * 86400), 1, 5e-3);
  // The speed is the circumference over the period (round-off).
  EXPECT_NEAR(
      circular_orbit_speed(3.844e8, 5.97216787e24 + moon_mass, G) * period / (2 * pi * 3.844e8), 1,
      1e-14);
}

}  // namespace
}  // namespace sphlab::analytic
