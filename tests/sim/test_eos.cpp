// Equations of state: pressure and sound speed against a numerical dP/drho (thesis eq. 38).
#include <gtest/gtest.h>

#include <cmath>

#include "sim/eos/eos.hpp"

namespace sphlab::eos {
namespace {

// Central differences with delta = 1e-5 rho: truncation O(delta^2) ~ 1e-10, so a relative
// tolerance of 1e-7 leaves room for round-off.
constexpr double relative_tolerance = 1e-7;

TEST(Eos, PolytropeSoundSpeedIsDerivative) {
  const Polytrope law{128.3, 1.0};
  for (double rho : {10.0, 3344.0, 1e4}) {
    const double d = 1e-5 * rho;
    const double numeric = (law(rho + d, 0).pressure - law(rho - d, 0).pressure) / (2 * d);
    const double c = law(rho, 0).sound_speed;
    EXPECT_NEAR(c * c, numeric, relative_tolerance * numeric);
    EXPECT_NEAR(law(rho, 0).pressure, 128.3 * rho * rho, 1e-12 * rho * rho * 128.3);  // eq. (35)
  }
}

TEST(Eos, PolytropeSoundSpeedMatchesEquation39) {
  const Polytrope law{3.7e5, 1.5};
  const double rho = 2.0;
  const double expected = (law.n + 1) / law.n * law.K * std::pow(rho, 1 / law.n);
  EXPECT_NEAR(std::pow(law(rho, 0).sound_speed, 2), expected, 1e-12 * expected);
}

TEST(Eos, WadaKokuboSoundSpeedIsIsentropicDerivative) {
  // Along an adiabat du = P / rho^2 drho; the central difference cancels the adiabat's
  // curvature to second order.
  const WadaKokubo law{1.01, 1.0, 6.0};
  for (double rho : {500.0, 4000.0}) {
    for (double u : {1e3, 1e6, 1e8}) {
      const double p = law(rho, u).pressure;
      const double d = 1e-5 * rho, du = p / (rho * rho) * d;
      const double numeric =
          (law(rho + d, u + du).pressure - law(rho - d, u - du).pressure) / (2 * d);
      const double c = law(rho, u).sound_speed;
      EXPECT_NEAR(c * c, numeric, relative_tolerance * numeric) << rho << " " << u;
    }
  }
}

TEST(Eos, WadaKokuboReducesToItsTwoTerms) {
  const double rho = 3000, u = 2e6;
  const WadaKokubo cold{1.01, 1.0, 6.0};
  // u = 0: only the cold (temperature-independent) term, C (n/3 + 1 - gamma) rho^(n/3 + 1).
  EXPECT_NEAR(cold(rho, 0).pressure, 1.0 * (2 + 1 - 1.01) * std::pow(rho, 3),
              1e-12 * std::pow(rho, 3));
  // C = 0: the ideal gas (gamma - 1) rho u, with its adiabatic sound speed.
  const WadaKokubo no_cold{1.4, 0.0, 6.0};
  const IdealGas ideal{1.4};
  EXPECT_NEAR(no_cold(rho, u).pressure, ideal(rho, u).pressure, 1e-12 * ideal(rho, u).pressure);
  EXPECT_NEAR(no_cold(rho, u).sound_speed, ideal(rho, u).sound_speed, 1e-12 * ideal(rho, u).sound_speed);
}

TEST(Eos, WadaKokuboColdEnergyGivesColdPressure) {
  // P_c = rho^2 du_c/drho with u_c = C rho^(n/3): with u = u_c the thermal part vanishes.
  const WadaKokubo law{1.01, 2.5, 4.5};
  const double rho = 1234;
  const double u_cold = law.internal_energy(rho);
  const double expected = rho * rho * 2.5 * (4.5 / 3) * std::pow(rho, 4.5 / 3 - 1);
  EXPECT_NEAR(law(rho, u_cold).pressure, expected, 1e-10 * expected);
}

TEST(Eos, BarotropicSoundSpeedIsDerivativeAndLimitsAreRight) {
  const Barotropic law{190.0, 1e-13, 5.0 / 3.0};
  for (double rho : {1e-16, 1e-13, 1e-10}) {
    const double d = 1e-5 * rho;
    const double numeric = (law(rho + d, 0).pressure - law(rho - d, 0).pressure) / (2 * d);
    EXPECT_NEAR(std::pow(law(rho, 0).sound_speed, 2), numeric, relative_tolerance * numeric);
  }
  // Far below rho_crit it is isothermal; far above, a gamma = 5/3 polytrope.
  EXPECT_NEAR(law(1e-19, 0).pressure / (190.0 * 190.0 * 1e-19), 1.0, 1e-3);
  const double high = 1e-7;
  EXPECT_NEAR(law(high, 0).pressure / (190.0 * 190.0 * high * std::pow(high / 1e-13, 2.0 / 3.0)),
              1.0, 1e-3);
}

TEST(Eos, IsothermalSoundSpeedFromTemperature) {
  // c_s^2 = k_B T / (mu m_H): 10 K molecular gas (mu = 2.33) has c_s ~ 0.19 km/s.
  const Isothermal law = Isothermal::from_temperature(10, 2.33);
  EXPECT_NEAR(law.sound_speed, 188.3, 0.5);
  EXPECT_NEAR(law(1e-15, 0).pressure, law.sound_speed * law.sound_speed * 1e-15, 1e-30);
}

}  // namespace
}  // namespace sphlab::eos
