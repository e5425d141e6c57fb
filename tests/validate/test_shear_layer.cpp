// The linear growth rate of a shear layer, the Kelvin-Helmholtz case's reference: against its
// two limits with published values, a vortex sheet (Chandrasekhar 1961) and the uniform-density
// tanh layer (Michalke 1964).
#include <gtest/gtest.h>

#include <cmath>

#include "common/constants.hpp"
#include "sim/analytic/shear_layer.hpp"

namespace sphlab::analytic {
namespace {

// McNally et al.'s contrast and shear, the seeded mode's k = 4 pi.
constexpr double light = 1, dense = 2, u_light = 0.5, u_dense = -0.5;
const double k = 4 * constants::pi;

double deficit(double smoothing) {
  const ShearMode mode =
      shear_layer_mode(mcnally_profile(light, dense, u_light, u_dense, smoothing), k);
  return 1 - mode.growth_rate / vortex_sheet_rate(light, dense, u_light - u_dense, k);
}

// A layer thin against the wavelength grows as the sheet does, less a part first order in k L:
// halving L halves the deficit, and the deficit is a few k L (2.3 k L measured).
TEST(ShearLayer, AThinLayerTendsToTheVortexSheet) {
  const double thin = 1e-3, thinner = 0.5e-3;
  const double d = deficit(thin), d_half = deficit(thinner);
  EXPECT_GT(d, 0);
  EXPECT_LT(d, 3 * k * thin);
  // First order: d(L/2) / d(L) = 1/2 up to the next order's k L (1 %).
  EXPECT_NEAR(d_half / d, 0.5, 0.02);
}

// Michalke (1964): U = tanh(y) at uniform density grows fastest at k = 0.4446, at 0.1897 (both
// to the four digits published), and by symmetry its mode does not travel.
TEST(ShearLayer, ATanhLayerGrowsAtMichalkesRate) {
  ShearProfile tanh_layer;
  tanh_layer.density = [](double) { return 1.0; };
  tanh_layer.velocity = [](double y) { return std::tanh(y); };
  tanh_layer.shear = [](double y) { return 1 / std::pow(std::cosh(y), 2); };
  tanh_layer.half_width = 16;  // 1 - tanh(16) = 2.5e-14
  const ShearMode mode = shear_layer_mode(tanh_layer, 0.4446);
  EXPECT_NEAR(mode.growth_rate, 0.1897, 0.5e-4);
  EXPECT_NEAR(mode.phase_speed.real(), 0, 1e-9);
  // Beyond k a = 1 the layer is stable: no growing mode to find.
  EXPECT_THROW(shear_layer_mode(tanh_layer, 1.2), std::runtime_error);
}

// Exchanging the two gases mirrors the flow: the same growth and phase speed.
TEST(ShearLayer, MirroringTheLayerKeepsItsGrowth) {
  const ShearMode a = shear_layer_mode(mcnally_profile(light, dense, u_light, u_dense, 0.025), k);
  const ShearMode b = shear_layer_mode(mcnally_profile(dense, light, u_dense, u_light, 0.025), k);
  EXPECT_NEAR(a.growth_rate, b.growth_rate, 1e-9 * a.growth_rate);
  EXPECT_NEAR(a.phase_speed.real(), b.phase_speed.real(), 1e-9);
  // McNally et al.'s layer (L = 0.025): about half the sheet's rate (k L = 0.31).
  EXPECT_GT(a.growth_rate, 0.4 * vortex_sheet_rate(light, dense, 1, k));
  EXPECT_LT(a.growth_rate, 0.6 * vortex_sheet_rate(light, dense, 1, k));
}

}  // namespace
}  // namespace sphlab::analytic
