// The exact solutions the standard hydrodynamics tests are judged against: the Riemann solver
// against Toro's tabulated star states, the Sedov-Taylor constant against its published values,
// and each solution against the conservation laws and jump conditions it must satisfy.
#include <gtest/gtest.h>

#include <cmath>

#include "common/constants.hpp"
#include "sim/analytic/gresho.hpp"
#include "sim/analytic/noh.hpp"
#include "sim/analytic/riemann.hpp"
#include "sim/analytic/sedov.hpp"

namespace sphlab::analytic {
namespace {

struct ToroTest {
  GasState left, right;
  double p_star, u_star, rho_star_left, rho_star_right;
};

// Toro (2009), Table 4.1 (the five tests, gamma = 1.4) and Table 4.3 (their exact star states),
// printed to six significant digits or five decimals.
const ToroTest toro_tests[] = {
    {{1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 0.30313, 0.92745, 0.42632, 0.26557},
    {{1.0, -2.0, 0.4}, {1.0, 2.0, 0.4}, 0.00189, 0.00000, 0.02185, 0.02185},
    {{1.0, 0.0, 1000.0}, {1.0, 0.0, 0.01}, 460.894, 19.5975, 0.57506, 5.99924},
    {{1.0, 0.0, 0.01}, {1.0, 0.0, 100.0}, 46.0950, -6.19633, 5.99242, 0.57511},
    {{5.99924, 19.5975, 460.894}, {5.99242, -6.19633, 46.0950}, 1691.64, 8.68975, 14.2823, 31.0426},
};

// Agreement to the table's printed digits: half a unit in the last place it prints (five
// decimals or six significant digits, whichever is coarser), plus the rounding of its inputs
// in Test 5 (themselves six-digit values).
void expect_printed(double value, double table, const char* what, int test) {
  const double half_unit = std::max(0.5e-5, 0.5e-5 * std::abs(table));
  EXPECT_NEAR(value, table, 2 * half_unit) << what << " of Toro's test " << test;
}

TEST(RiemannSolver, ReproducesToroTabulatedStarStates) {
  int number = 1;
  for (const ToroTest& t : toro_tests) {
    const RiemannSolution s(t.left, t.right, 1.4);
    expect_printed(s.star_pressure(), t.p_star, "p*", number);
    expect_printed(s.star_velocity(), t.u_star, "u*", number);
    expect_printed(s.star_density_left(), t.rho_star_left, "rho*L", number);
    expect_printed(s.star_density_right(), t.rho_star_right, "rho*R", number);
    ++number;
  }
}

// Across Sod's right shock, moving at S, mass and momentum fluxes are continuous
// (Rankine-Hugoniot); the left rarefaction is isentropic; far from the origin the initial
// states are untouched. Checked on sampled states, so the sampling is tested with the solver.
TEST(RiemannSolver, SodSolutionSatisfiesTheJumpConditions) {
  const GasState left{1, 0, 1}, right{0.125, 0, 0.1};
  const double g = 1.4;
  const RiemannSolution s(left, right, g);
  const GasState far_left = s.sample(-10), far_right = s.sample(10);
  EXPECT_EQ(far_left.density, 1);
  EXPECT_EQ(far_right.pressure, 0.1);
  // The shock lies where the density jumps from the star value to the right state.
  double lo = s.star_velocity(), hi = 5;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (s.sample(mid).density > 0.2 ? lo : hi) = mid;
  }
  const double S = 0.5 * (lo + hi);
  const GasState behind = s.sample(S - 1e-9), ahead = s.sample(S + 1e-9);
  const double mass_behind = behind.density * (behind.velocity - S);
  const double mass_ahead = ahead.density * (ahead.velocity - S);
  EXPECT_NEAR(mass_behind, mass_ahead, 1e-10 * std::abs(mass_ahead));
  const double momentum_behind = mass_behind * behind.velocity + behind.pressure;
  const double momentum_ahead = mass_ahead * ahead.velocity + ahead.pressure;
  EXPECT_NEAR(momentum_behind, momentum_ahead, 1e-10);
  for (double xi : {-1.1, -0.8, -0.3, 0.0})  // inside the fan and the star region left of the contact
    EXPECT_NEAR(s.sample(xi).pressure / std::pow(s.sample(xi).density, g), 1.0, 1e-12) << xi;
}

TEST(RiemannSolver, RefusesStatesThatOpenAVacuum) {
  EXPECT_THROW(RiemannSolution({1, -20, 0.4}, {1, 20, 0.4}, 1.4), std::domain_error);
  EXPECT_THROW(RiemannSolution({0, 0, 1}, {1, 0, 1}, 1.4), std::invalid_argument);
}

// The values quoted for the spherical blast (Sedov 1959; Kamm & Timmes 2007): xi_0 = 1.0328
// for gamma = 1.4 and 1.1517 for 5/3, to the four decimals they are printed with.
TEST(SedovTaylor, ConstantMatchesPublishedValues) {
  EXPECT_NEAR(SedovTaylor(1.4).xi0(), 1.0328, 1e-4);
  EXPECT_NEAR(SedovTaylor(5.0 / 3.0).xi0(), 1.1517, 1e-4);
}

// Just behind the shock the strong-shock jump conditions hold (LL §89): rho = (g+1)/(g-1) rho_0,
// v = 2/(g+1) dR/dt, P = 2/(g+1) rho_0 (dR/dt)^2 with dR/dt = 2R / 5t; and the energy between
// the centre and the shock, integrated from the profile, is E.
TEST(SedovTaylor, ProfileMeetsJumpConditionsAndHoldsTheEnergy) {
  for (const double g : {1.4, 5.0 / 3.0}) {
    const SedovTaylor sedov(g);
    const double E = 1, rho0 = 1, t = 0.05;
    const double R = sedov.shock_radius(E, rho0, t), Rdot = 0.4 * R / t;
    const auto at_shock = sedov.state(R * (1 - 1e-12), t, E, rho0);
    EXPECT_NEAR(at_shock.density, (g + 1) / (g - 1) * rho0, 1e-6);
    EXPECT_NEAR(at_shock.velocity / (2 / (g + 1) * Rdot), 1.0, 1e-6);
    EXPECT_NEAR(at_shock.pressure / (2 / (g + 1) * rho0 * Rdot * Rdot), 1.0, 1e-6);
    EXPECT_EQ(sedov.state(1.01 * R, t, E, rho0).density, rho0);
    double energy = 0;
    const int shells = 20000;
    for (int k = 0; k < shells; ++k) {  // midpoint rule: the profile is smooth inside
      const double r = (k + 0.5) * R / shells;
      const auto s = sedov.state(r, t, E, rho0);
      energy += 4 * constants::pi * r * r * (R / shells) *
                (0.5 * s.density * s.velocity * s.velocity + s.pressure / (g - 1));
    }
    // The midpoint rule on 20000 shells errs by about (R/N)^2 times the profile's curvature,
    // 1e-8 of E here; the bound leaves room for that, not for a wrong profile.
    EXPECT_NEAR(energy, E, 1e-6) << "gamma " << g;
  }
}

TEST(Noh, PostShockStateConservesMassAndEnergy) {
  const Noh noh{.gamma = 5.0 / 3.0, .density = 1, .speed = 1};
  EXPECT_DOUBLE_EQ(noh.post_shock_density(), 64);
  const double t = 0.6, rs = noh.shock_radius(t);
  // The shocked sphere holds the gas that started inside rs + v t.
  const double r0 = rs + noh.speed * t;
  EXPECT_NEAR(noh.post_shock_density() * rs * rs * rs, noh.density * r0 * r0 * r0, 1e-12);
  // Its internal energy is the kinetic energy that gas brought in.
  const auto inside = noh.state(0.5 * rs, t);
  EXPECT_NEAR(inside.pressure / ((noh.gamma - 1) * inside.density), 0.5, 1e-14);
  EXPECT_NEAR(noh.state(2 * rs, t).density, std::pow(1 + t / (2 * rs), 2), 1e-14);
}

TEST(Gresho, PressureBalancesTheRotationEverywhere) {
  for (double r = 0.01; r < 0.6; r += 0.01) {
    const double h = 1e-6;
    const double dPdr = (gresho_pressure(r + h) - gresho_pressure(r - h)) / (2 * h);
    const double v = gresho_velocity(r);
    if (std::abs(r - 0.2) > 2 * h && std::abs(r - 0.4) > 2 * h) {
      EXPECT_NEAR(dPdr, v * v / r, 1e-6) << r;  // the central difference's error, h^2 P'''
    }
  }
  EXPECT_NEAR(gresho_pressure(0.2 - 1e-12), gresho_pressure(0.2 + 1e-12), 1e-9);
  EXPECT_NEAR(gresho_pressure(0.4 - 1e-12), gresho_pressure(0.4 + 1e-12), 1e-9);
}

}  // namespace
}  // namespace sphlab::analytic
