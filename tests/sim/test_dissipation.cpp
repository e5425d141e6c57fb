// The viscosity switch (sim/hydro/viscosity_switch.hpp, Morris & Monaghan 1997) and artificial
// conductivity (sim/hydro/forces.hpp, Price 2008): alpha stays between its floor and its cap,
// rises in a shock and decays in smooth flow; the conductivity carries heat from hot to cold
// and conserves the total energy to round-off.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "random_sets.hpp"
#include "sim/hydro/density.hpp"
#include "sim/hydro/forces.hpp"
#include "sim/hydro/viscosity_switch.hpp"
#include "sim/ic/region.hpp"
#include "sim/run/simulation.hpp"
#include "sim/tree/neighbours.hpp"
#include "sim/tree/octree.hpp"

namespace sphlab {
namespace {

TEST(ViscositySwitch, AlphaStaysBetweenItsFloorAndItsCap) {
  const hydro::ViscositySwitch s{hydro::SwitchKind::morris_monaghan, 0.1, 1.5, 0.2};
  std::mt19937_64 random(1);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int k = 0; k < 100000; ++k) {
    const double alpha = s.alpha_min + (s.alpha_max - s.alpha_min) * unit(random);
    const double dt = std::pow(10.0, -6 + 9 * unit(random));       // 1e-6 .. 1e3 tau-ish
    const double div = (unit(random) - 0.5) * std::pow(10.0, 4 * unit(random));
    const double c = std::pow(10.0, -2 + 4 * unit(random));
    const double h = std::pow(10.0, -3 + 3 * unit(random));
    const double next = hydro::evolved_alpha(alpha, dt, div, c, h, s);
    // The exact solution is a weighted mean of alpha, alpha_min and alpha_max (its form in
    // viscosity_switch.hpp); a few roundings of alpha_max at most.
    ASSERT_GE(next, s.alpha_min - 1e-15) << alpha << " " << dt << " " << div;
    ASSERT_LE(next, s.alpha_max + 1e-15) << alpha << " " << dt << " " << div;
  }
}

TEST(ViscositySwitch, DecaysExponentiallyAndRisesUnderCompression) {
  const hydro::ViscositySwitch s{hydro::SwitchKind::morris_monaghan, 0.1, 1.0, 0.2};
  const double c = 2, h = 0.1, tau = h / (s.decay * c);
  // Expanding or still gas: alpha - alpha_min decays as exp(-t / tau), exactly, in one step or
  // in many (the integration is exact for frozen div v, c, h; round-off only).
  double alpha = 1.0;
  for (int k = 0; k < 100; ++k) alpha = hydro::evolved_alpha(alpha, 0.01 * tau, 0.5, c, h, s);
  EXPECT_NEAR(alpha - s.alpha_min, 0.9 * std::exp(-1.0), 1e-14);
  // Compressed at a rate well above 1 / tau: alpha approaches its equilibrium
  // (alpha_min / tau + S alpha_max) / (1 / tau + S), here within 1 % of the cap.
  alpha = s.alpha_min;
  const double squeeze = 1000 / tau;
  for (int k = 0; k < 10; ++k) alpha = hydro::evolved_alpha(alpha, 0.001 * tau, -squeeze, c, h, s);
  const double equilibrium = (s.alpha_min / tau + squeeze * s.alpha_max) / (1 / tau + squeeze);
  EXPECT_NEAR(alpha, equilibrium + (s.alpha_min - equilibrium) * std::exp(-0.01 * (1 + 1000)),
              1e-14);
  EXPECT_GT(alpha, 0.99 * s.alpha_max);
}

// Cullen & Dehnen's indicator is the steepening of the compression: a compression that holds
// steady, however strong, leaves alpha to decay, where Morris & Monaghan's source would hold it
// near the cap; a compression steepening over a kernel faster than c^2 / h^2 raises it at once.
TEST(ViscositySwitch, CullenDehnenIgnoresSteadyCompressionAndJumpsWhenItSteepens) {
  const hydro::ViscositySwitch s{hydro::SwitchKind::cullen_dehnen, 0.1, 1.0, 0.2};
  const double c = 2, h = 0.1, tau = h / (s.decay * c), dt = 0.01 * tau;
  // Steady compression at 100 / tau: alpha decays from the cap exactly as exp(-t / tau) to
  // alpha_loc = 0, held at the floor (round-off only: the integration is exact per step).
  double alpha = 1.0;
  for (int k = 0; k < 100; ++k)
    alpha = hydro::evolved_alpha_cullen_dehnen(alpha, dt, -100 / tau, -100 / tau, c, h, s);
  EXPECT_NEAR(alpha, std::exp(-1.0), 1e-13);
  for (int k = 0; k < 1000; ++k)
    alpha = hydro::evolved_alpha_cullen_dehnen(alpha, dt, -100 / tau, -100 / tau, c, h, s);
  EXPECT_EQ(alpha, s.alpha_min);
  // div v falling by c^2 / h^2 per unit time over one step: A = c^2, alpha_loc = alpha_max / 2,
  // taken at once.
  const double before = -1.0 / tau, after = before - (c * c / (h * h)) * dt;
  EXPECT_NEAR(hydro::evolved_alpha_cullen_dehnen(s.alpha_min, dt, before, after, c, h, s),
              0.5 * s.alpha_max, 1e-12);
  // A far steeper fall in expanding gas (div v > 0 still) is no shock: alpha keeps decaying.
  EXPECT_LT(hydro::evolved_alpha_cullen_dehnen(0.5, dt, 2 / tau, 1 / tau, c, h, s), 0.5);
  // Cold gas (c = 0) and a steepening: the cap, and never beyond it or below the floor.
  std::mt19937_64 random(2);
  std::uniform_real_distribution<double> unit(0, 1);
  EXPECT_EQ(hydro::evolved_alpha_cullen_dehnen(0.2, dt, -1, -2, 0, h, s), s.alpha_max);
  for (int k = 0; k < 100000; ++k) {
    const double a = s.alpha_min + (s.alpha_max - s.alpha_min) * unit(random);
    const double step = std::pow(10.0, -6 + 9 * unit(random));
    const double d0 = (unit(random) - 0.5) * std::pow(10.0, 4 * unit(random));
    const double d1 = (unit(random) - 0.5) * std::pow(10.0, 4 * unit(random));
    const double next = hydro::evolved_alpha_cullen_dehnen(a, step, d0, d1, c, h, s);
    ASSERT_GE(next, s.alpha_min);
    ASSERT_LE(next, s.alpha_max);
  }
}

// A small Sod tube (Sod 1978; gamma = 5/3, rho 1 / 0.125, P 1 / 0.1) in a periodic box, dense
// gas in |x| < 0.5: at t = 0.1 the shock from x = 0.5 stands at 0.5 + 1.8445 t = 0.684 (Toro's
// star state) and the rarefaction's head at 0.5 - 1.29 t = 0.37, so |x| < 0.3 is still at rest.
struct Tube {
  PhysicsConfig physics;
  Particles gas;
};

Tube sod_tube(const Integrator& integrator, double conductivity,
              hydro::SwitchKind kind = hydro::SwitchKind::morris_monaghan) {
  Tube t;
  const int cells = 10;  // fcc cells per unit in the dense gas
  const double across = 0.8;  // 4 thin cells: room for 57 neighbours' support (1.5 cells)
  t.physics.eos = eos::IdealGas{5.0 / 3.0};
  t.physics.gravity.enabled = false;
  t.physics.hydro.kernels = {kernels::KernelName::cubic_spline, kernels::KernelName::cubic_spline};
  t.physics.hydro.viscosity_switch = {kind, 0.1, 1.0, 0.2};
  t.physics.hydro.conductivity = conductivity;
  t.physics.integrator = integrator;
  t.physics.timestep.courant = 0.2;
  t.physics.domain = {.periodic = true,
                      .origin = Vec3(-1, -0.5 * across, -0.5 * across),
                      .box = Vec3(2, across, across)};
  const double mass = 1.0 / (4.0 * cells * cells * cells);
  const auto add = [&](double lo, double hi, double rho, double p) {
    ic::RegionSpec r;
    r.lower = Vec3(lo, -0.5 * across, -0.5 * across);
    r.upper = Vec3(hi, 0.5 * across, 0.5 * across);
    r.lattice = ic::Lattice::fcc;
    r.density = rho;
    r.internal_energy = p / ((5.0 / 3.0 - 1) * rho);
    t.gas.append(ic::fill_region(r, mass, 57));
  };
  add(-1, -0.5, 0.125, 0.1);
  add(-0.5, 0.5, 1.0, 1.0);
  add(0.5, 1, 0.125, 0.1);
  return t;
}

void expect_switch_rises_in_the_shock(const Integrator& integrator, const char* name,
                                      hydro::SwitchKind kind = hydro::SwitchKind::morris_monaghan,
                                      double least_in_the_shock = 0.3) {
  Tube t = sod_tube(integrator, 0, kind);
  Simulation sim(t.physics, std::move(t.gas), {});
  sim.initialise(true);
  while (sim.time() < 0.1 - 1e-12) sim.step(0.1 - sim.time());
  const Particles& p = sim.gas();
  double shocked = 0, at_rest = 0, lowest = 1, highest = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = std::abs(p.position[i].x()), alpha = p.viscosity_alpha[i];
    lowest = std::min(lowest, alpha);
    highest = std::max(highest, alpha);
    if (std::abs(x - 0.684) < 0.1) shocked = std::max(shocked, alpha);
    if (x < 0.15) at_rest = std::max(at_rest, alpha);
  }
  EXPECT_GE(lowest, 0.1 - 1e-15) << name;
  EXPECT_LE(highest, 1.0 + 1e-15) << name;
  // Through a shock the source integrates to ln(rho_2 / rho_1) (continuity: d ln rho / dt =
  // -div v), whatever the resolution, so without decay alpha would rise by (alpha_max -
  // alpha_min)(1 - rho_1 / rho_2) = 0.46 for Sod's 0.125 -> 0.230, to 0.51; the decay during the
  // passage takes part of it back (measured 0.40 with each integrator). Three times the floor
  // shows the source at work. The rarefaction's smoothed head reaches |x| ~ 0.22 by t = 0.1, so
  // |x| < 0.15 is untouched gas, which keeps its floor but for the lattices' small start-up
  // adjustment (measured 0.1005 to 0.1006). Cullen & Dehnen's alpha is not bounded by the
  // density jump: it takes alpha_loc as the shock arrives (measured 0.78 with each integrator)
  // and is exactly at its floor in the gas at rest, where div v does not change.
  EXPECT_GT(shocked, least_in_the_shock) << name;
  EXPECT_LT(at_rest, 0.1 + 1e-3) << name;
}

TEST(ViscositySwitch, RisesInAShockAndStaysAtItsFloorInGasAtRest) {
  expect_switch_rises_in_the_shock(LeapfrogIntegrator{}, "leapfrog");
  expect_switch_rises_in_the_shock(LeapfrogIntegrator{true}, "block leapfrog");
  expect_switch_rises_in_the_shock(BeemanIntegrator{}, "Beeman");
}

TEST(ViscositySwitch, CullenDehnenRisesInAShockAndStaysAtItsFloorInGasAtRest) {
  // Twice Morris & Monaghan's 0.3: their bound (1 - rho_1 / rho_2) does not hold it.
  const auto kind = hydro::SwitchKind::cullen_dehnen;
  expect_switch_rises_in_the_shock(LeapfrogIntegrator{}, "leapfrog, C&D", kind, 0.6);
  expect_switch_rises_in_the_shock(LeapfrogIntegrator{true}, "block leapfrog, C&D", kind, 0.6);
  expect_switch_rises_in_the_shock(BeemanIntegrator{}, "Beeman, C&D", kind, 0.6);
}

TEST(Conductivity, ConservesEnergyInTheTubeToTheIntegratorsError) {
  // KDK leapfrog with global steps, the switch and alpha_u = 1: the pair terms conserve
  // E_kin + E_int exactly (the next test), so what remains is the leapfrog's second-order
  // truncation, measured ~1e-5 on this tube without conductivity (sod_case's own record).
  Tube t = sod_tube(LeapfrogIntegrator{}, 1.0);
  Simulation sim(t.physics, std::move(t.gas), {});
  sim.initialise(true);
  const Diagnostics start = sim.diagnostics();
  while (sim.time() < 0.1 - 1e-12) sim.step(0.1 - sim.time());
  const Diagnostics end = sim.diagnostics();
  EXPECT_LT(std::abs(end.total_energy() - start.total_energy()) / start.total_energy(), 1e-4);
}

// A clustered cloud moving at random with internal energies spread over a factor 10, an ideal
// gas: its pair forces with conductivity on, and the same with it off.
struct Rates {
  Particles with, without;
};
Rates cloud_rates(std::uint64_t seed) {
  Particles p = testing::random_cloud(3000, seed, true, 3.0, 0.06);
  std::mt19937_64 random(seed);
  std::normal_distribution<double> gaussian(0, 0.3);
  std::uniform_real_distribution<double> energy(0.2, 2.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i] = Vec3(gaussian(random), gaussian(random), gaussian(random));
    p.internal_energy[i] = energy(random);
  }
  tree::Octree tree;
  p.permute(tree.build(p.position));
  tree::NeighbourLists lists;
  tree::find_neighbours(tree, p.position, p.smoothing_length, lists);
  hydro::compute_density<kernels::WendlandC4>(p, lists);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.pressure[i] = (2.0 / 3.0) * p.density[i] * p.internal_energy[i];
    p.sound_speed[i] = std::sqrt((5.0 / 3.0) * p.pressure[i] / p.density[i]);
  }
  Rates r{p, p};
  hydro::Viscosity visc;
  hydro::compute_hydro_forces<kernels::WendlandC4>(r.without, lists, visc);
  visc.conductivity = 1.0;
  hydro::compute_hydro_forces<kernels::WendlandC4>(r.with, lists, visc);
  return r;
}

TEST(Conductivity, ConservesTheTotalEnergyToRoundOff) {
  const Rates r = cloud_rates(3);
  // dE/dt = sum_i m_i (v_i . a_i + du_i/dt): every pair's work, heating and conduction cancel,
  // so the sum is summation round-off, ~N_neighbours eps of the sum of magnitudes.
  double rate = 0, scale = 0, conduction = 0, conduction_scale = 0, heating_scale = 0;
  for (std::size_t i = 0; i < r.with.size(); ++i) {
    const double m = r.with.mass[i];
    const double work = r.with.velocity[i].dot(r.with.acceleration[i]);
    rate += m * (work + r.with.internal_energy_rate[i]);
    scale += m * (std::abs(work) + std::abs(r.with.internal_energy_rate[i]));
    const double exchange = r.with.internal_energy_rate[i] - r.without.internal_energy_rate[i];
    conduction += m * exchange;
    conduction_scale += m * std::abs(exchange);
    heating_scale += m * std::abs(r.without.internal_energy_rate[i]);
  }
  // The conduction is a real part of the heating here, not a round-off's worth.
  EXPECT_GT(conduction_scale, 0.05 * heating_scale);
  EXPECT_LT(std::abs(rate), 1e-13 * scale);
  EXPECT_LT(std::abs(conduction), 1e-13 * conduction_scale);
}

TEST(Conductivity, CarriesHeatFromTheHotterParticleToTheCooler) {
  Rates r = cloud_rates(5);
  // The hottest particle loses heat by conduction, the coolest gains it: each one's every pair
  // exchange has the sign of u_j - u_i (F_ij <= 0).
  const auto exchange = [&](std::size_t i) {
    return r.with.internal_energy_rate[i] - r.without.internal_energy_rate[i];
  };
  const auto [coolest, hottest] =
      std::minmax_element(r.with.internal_energy.begin(), r.with.internal_energy.end());
  const auto hot = static_cast<std::size_t>(hottest - r.with.internal_energy.begin());
  const auto cool = static_cast<std::size_t>(coolest - r.with.internal_energy.begin());
  EXPECT_LT(exchange(hot), 0);
  EXPECT_GT(exchange(cool), 0);
}

}  // namespace
}  // namespace sphlab
