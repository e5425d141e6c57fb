// Block time steps (thesis §7.2.4): power-of-two bins, bins moving up only when synchronised,
// and Saitoh & Makino's (2009) limiter, which wakes a particle whose neighbour's step drops.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sim/run/simulation.hpp"
#include "sim/timestep/individual_step.hpp"
#include "sim/timestep/time_bins.hpp"

namespace sphlab::timestep {
namespace {

TEST(TimeBins, BinIsTheLargestPowerOfTwoDivisionNotAboveTheStep) {
  EXPECT_EQ(bin_for_step(1.0, 1.0), 0);
  EXPECT_EQ(bin_for_step(5.0, 1.0), 0);  // longer than the cycle: the longest bin
  EXPECT_EQ(bin_for_step(0.3, 1.0), 2);  // the thesis's example: 0.3 s of 1 s goes to 1/4 s
  EXPECT_EQ(bin_for_step(0.25, 1.0), 2);
  EXPECT_EQ(bin_for_step(std::nextafter(0.25, 0.0), 1.0), 3);
  EXPECT_EQ(bin_for_step(1e-15, 1.0), max_depth + 1);  // below the finest bin: collapsed
  std::mt19937_64 random(1);
  std::uniform_real_distribution<double> exponent(-30, 2);
  for (int trial = 0; trial < 10000; ++trial) {
    const double cycle = std::exp2(exponent(random)) * 3.7;
    const double dt = std::exp2(exponent(random)) * cycle;
    const int bin = bin_for_step(dt, cycle);
    if (dt >= cycle) {
      EXPECT_EQ(bin, 0);
      continue;
    }
    // Exact comparisons: the bin's step is a power-of-two division of the cycle.
    EXPECT_LE(std::ldexp(cycle, -bin), dt) << dt << " " << cycle;
    EXPECT_GT(std::ldexp(cycle, -(bin - 1)), dt) << dt << " " << cycle;
  }
}

TEST(TimeBins, BinsMoveUpOnlyOnTheirBoundaries) {
  // At the start of the cycle every bin is aligned.
  EXPECT_EQ(aligned_bin(0, 0), 0);
  // Half-way through the cycle a particle may step at most half the cycle.
  EXPECT_EQ(aligned_bin(0, bin_ticks(1)), 1);
  // Three eighths in, the step must end on the grid of bin 3 first.
  EXPECT_EQ(aligned_bin(1, 3 * bin_ticks(3)), 3);
  // Moving down is always allowed.
  EXPECT_EQ(aligned_bin(7, 3 * bin_ticks(3)), 7);
}

// One particle's step is C_0 times the smallest of eq. (56), (58) and (59), each as the thesis
// writes it; the limits say which one sets it. Round-off only: a few ulps.
TEST(TimeBins, StepIsTheCourantNumberTimesTheSmallestLimit) {
  Particles p;
  p.resize(1);
  p.smoothing_length[0] = 2.0;
  p.sound_speed[0] = 3.0;
  p.velocity_divergence[0] = -0.5;
  p.max_mu[0] = 0.25;
  p.acceleration[0] = Vec3(0, 3, 4);  // |a| = 5
  p.velocity[0] = Vec3(0.5, 0, 0);
  const hydro::Viscosity viscosity{1.0, 2.0, 0.01};
  Settings settings;
  settings.courant = 0.3;
  const double softening = 1.5;  // below h: eq. (58) takes the softening length
  const StepLimits limits = particle_step_limits(p, 0, viscosity, true, softening, settings);
  const double signal = 2.0 * 0.5 + 3.0 + 1.2 * (1.0 * 3.0 + 2.0 * 0.25);
  EXPECT_NEAR(limits.cfl, 2.0 / signal, 4e-16 * limits.cfl);
  EXPECT_NEAR(limits.force, std::sqrt(1.5 / 5.0), 4e-16 * limits.force);
  EXPECT_NEAR(limits.velocity, 2.0 / 0.5, 4e-16 * limits.velocity);
  EXPECT_EQ(limits.smallest(), limits.cfl);  // 0.25 s against 0.55 s and 4 s
  EXPECT_DOUBLE_EQ(particle_step(p, 0, viscosity, true, softening, settings), 0.3 * limits.cfl);

  p.acceleration[0] = Vec3(0, 0, 100);  // a violent kick: eq. (58) takes over
  EXPECT_EQ(particle_step_limits(p, 0, viscosity, true, softening, settings).smallest(),
            std::sqrt(1.5 / 100.0));
  p.acceleration[0] = Vec3::Zero();
  p.velocity[0] = Vec3(100, 0, 0);  // fast: eq. (59) takes over, unless it is switched off
  EXPECT_EQ(particle_step_limits(p, 0, viscosity, true, softening, settings).smallest(), 0.02);
  settings.velocity_limiter = false;
  const StepLimits without = particle_step_limits(p, 0, viscosity, true, softening, settings);
  EXPECT_TRUE(std::isinf(without.velocity));
  EXPECT_EQ(without.smallest(), without.cfl);
}

// A cubic lattice of gas at rest, hydro only, one hot particle P in the middle whose sound speed
// (and so its step) is twice its neighbours', so that it sits one bin below them.
struct Lattice {
  Particles gas;
  std::size_t hot = 0;  // index of P (also its id)
};

Lattice hot_spot_lattice() {
  constexpr int side = 8;
  Lattice lattice;
  lattice.gas.resize(side * side * side);
  std::size_t k = 0;
  for (int x = 0; x < side; ++x)
    for (int y = 0; y < side; ++y)
      for (int z = 0; z < side; ++z, ++k) {
        lattice.gas.position[k] = Vec3(x, y, z);
        lattice.gas.mass[k] = 1;
        lattice.gas.smoothing_length[k] = 2.4;
        lattice.gas.internal_energy[k] = 1;
        lattice.gas.id[k] = static_cast<std::uint32_t>(k);
        if (x == side / 2 && y == side / 2 && z == side / 2) lattice.hot = k;
      }
  lattice.gas.internal_energy[lattice.hot] = 4;  // c twice its neighbours'
  return lattice;
}

PhysicsConfig block_hydro(bool limiter) {
  PhysicsConfig physics;
  physics.gravity.enabled = false;
  physics.eos = eos::IdealGas{5.0 / 3.0};
  physics.integrator = LeapfrogIntegrator{true};
  physics.timestep.max_dt = 100;  // far above every step: the bins follow the particles
  physics.timestep.timestep_limiter = limiter;
  return physics;
}

std::size_t index_of(const Particles& p, std::uint32_t id) {
  return static_cast<std::size_t>(std::find(p.id.begin(), p.id.end(), id) - p.id.begin());
}

struct WakeOutcome {
  double old_step = 0, new_step = 0;  // P's own step (s) before and after it dropped
  Tick new_step_end = 0;              // P's step end after the drop
  std::vector<Tick> neighbour_ends;   // P's neighbours' step ends at that moment
};

// Gives P a 10^4 times larger internal energy right after initialisation: at the end of its first
// step its sound speed is 100 times larger and its step drops ~100-fold, while its neighbours,
// one bin up, are half-way through their steps.
WakeOutcome shrink_hot_spot(bool limiter) {
  Lattice lattice = hot_spot_lattice();
  Simulation sim(block_hydro(limiter), lattice.gas, {});
  sim.initialise();
  const auto hot_id = static_cast<std::uint32_t>(lattice.hot);
  WakeOutcome outcome;
  const std::size_t start = index_of(sim.gas(), hot_id);
  outcome.old_step = sim.gas().time_step[start];
  sim.gas().internal_energy[start] *= 1e4;
  for (int step = 0; step < 20 && outcome.new_step == 0; ++step) {
    sim.step(std::numeric_limits<double>::infinity());
    const Particles& p = sim.gas();
    const std::size_t hot = index_of(p, hot_id);
    if (p.step_begin[hot] == 0) continue;  // P's first step is not over yet
    outcome.new_step = p.time_step[hot];
    outcome.new_step_end = p.step_end[hot];
    for (std::size_t j = 0; j < p.size(); ++j) {
      const double h = std::max(p.smoothing_length[j], p.smoothing_length[hot]);
      if (j != hot && (p.position[j] - p.position[hot]).norm() <= h)
        outcome.neighbour_ends.push_back(p.step_end[j]);
    }
  }
  return outcome;
}

TEST(TimeBins, NeighbourOfAShrinkingStepIsWokenWithinOneSmallStep) {
  const WakeOutcome woken = shrink_hot_spot(true);
  ASSERT_GT(woken.new_step, 0) << "P's first step never ended";
  // c rose 100-fold; the CFL step (eq. 56) drops by nearly as much (its h |div v| term grows
  // as P starts to expand): at least 50-fold.
  EXPECT_GT(woken.old_step / woken.new_step, 50);
  ASSERT_FALSE(woken.neighbour_ends.empty());
  // Every neighbour's step now ends no later than P's next one: woken at once, not at its
  // scheduled end twice P's old step after the start.
  for (const Tick end : woken.neighbour_ends) EXPECT_LE(end, woken.new_step_end);

  // Without the limiter they sleep on to the end of their long steps.
  const WakeOutcome asleep = shrink_hot_spot(false);
  ASSERT_FALSE(asleep.neighbour_ends.empty());
  for (const Tick end : asleep.neighbour_ends) EXPECT_GT(end, asleep.new_step_end);
}

TEST(TimeBins, ActiveStepsStayWithinFourTimesTheirNeighbours) {
  Lattice lattice = hot_spot_lattice();
  lattice.gas.internal_energy[lattice.hot] = 1e4;  // a 100 times shorter step from the start
  Simulation sim(block_hydro(true), lattice.gas, {});
  sim.initialise();
  int checked = 0;
  for (int step = 0; step < 30; ++step) {
    sim.step(std::numeric_limits<double>::infinity());
    const Particles& p = sim.gas();
    const Tick now = sim.current_tick();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.step_begin[i] != now || sim.synchronised()) continue;  // i has just taken a new step
      const Tick step_i = p.step_end[i] - p.step_begin[i];
      for (std::size_t j = 0; j < p.size(); ++j) {
        const double h = std::max(p.smoothing_length[i], p.smoothing_length[j]);
        if (i == j || (p.position[j] - p.position[i]).norm() > h) continue;
        // Saitoh & Makino: i's new step is at most 4 times each neighbour's, and each neighbour
        // becomes active within 4 of i's steps (woken if its own step would run longer).
        EXPECT_LE(step_i, 4 * (p.step_end[j] - p.step_begin[j])) << "step " << step;
        EXPECT_LE(p.step_end[j] - now, 4 * step_i) << "step " << step;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1000);
}


// A piston of gas at speed 1 driven into cold gas at rest (sound speed ~0.01): a shock runs into
// a medium whose own steps are 30 times longer than the piston's (Saitoh & Makino's test case).
// Returns, at the end of one cycle of max_dt, the mean |v - v_global| of the particles over the
// piston speed, against global leapfrog started from the same state.
double shock_deviation_from_global(bool limiter) {
  constexpr int length = 36, side = 6, piston_length = 8;
  Particles gas;
  gas.resize(length * side * side);
  std::size_t k = 0;
  for (int x = 0; x < length; ++x)
    for (int y = 0; y < side; ++y)
      for (int z = 0; z < side; ++z, ++k) {
        gas.position[k] = Vec3(x - piston_length, y, z);
        gas.velocity[k] = Vec3(x < piston_length ? 1.0 : 0.0, 0, 0);
        gas.mass[k] = 1;
        gas.smoothing_length[k] = 1.2;
        gas.internal_energy[k] = 1e-4;
        gas.id[k] = static_cast<std::uint32_t>(k);
      }
  PhysicsConfig block = block_hydro(limiter);
  block.timestep.max_dt = 8;
  PhysicsConfig global = block;
  global.integrator = LeapfrogIntegrator{false};
  Simulation reference(global, gas, {});
  Simulation sim(block, gas, {});
  reference.initialise();
  sim.initialise();
  constexpr double end = 8;
  do sim.step(end - sim.time());
  while (!sim.synchronised());
  while (reference.time() < end * (1 - 1e-12)) reference.step(end - reference.time());
  EXPECT_NEAR(sim.time(), end, 1e-12);
  const Particles& a = reference.gas();
  const Particles& b = sim.gas();
  std::vector<std::size_t> by_id(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) by_id[b.id[i]] = i;
  double deviation = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    deviation += (a.velocity[i] - b.velocity[by_id[a.id[i]]]).norm();
  return deviation / static_cast<double>(a.size());
}

TEST(TimeBins, ShockIntoColdGasIsResolvedOnlyWithTheLimiter) {
  const double with_limiter = shock_deviation_from_global(true);
  const double without = shock_deviation_from_global(false);
  // Measured: 0.012 with the limiter (block steps' own O(dt) departure from the global run) and
  // 0.12 without, where the cold gas ahead of the piston sleeps through the shock's arrival
  // and the piston runs into it unopposed for most of an 8 s step. The bounds sit between.
  EXPECT_LT(with_limiter, 0.03) << "without the limiter: " << without;
  EXPECT_GT(without, 0.06) << "with the limiter: " << with_limiter;
  EXPECT_GT(without, 4 * with_limiter);
}

}  // namespace
}  // namespace sphlab::timestep
