// The vector gather loops of sim/hydro (eight neighbours per lane set) against the scalar
// reference loops they replace: the same sums up to summation round-off, for every kernel, on
// all particles and on an active subset. Built twice: in test_sim_unit with the lanes the
// machine has, in test_sim_portable with the portable lanes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <type_traits>

#include "random_sets.hpp"
#include "sim/hydro/density.hpp"
#include "sim/hydro/forces.hpp"
#include "sim/hydro/grad_h.hpp"
#include "sim/hydro/velocity_gradient.hpp"
#include "sim/tree/neighbours.hpp"
#include "sim/tree/octree.hpp"

namespace sphlab {
namespace {

// A clustered cloud with h spread over a factor 3 (many pairs where h_ij = h_j > h_i), moving
// at random (approaching and receding pairs, so both branches of mu), pressures and sound
// speeds of a polytrope from the density.
struct Cloud {
  Particles p;
  tree::NeighbourLists lists;
};

Cloud cloud(std::size_t n, std::uint64_t seed) {
  Cloud s{testing::random_cloud(n, seed, true, 3.0, 0.06), {}};
  std::mt19937_64 random(seed + 7);
  std::normal_distribution<double> gaussian(0, 0.3);
  for (auto& v : s.p.velocity) v = Vec3(gaussian(random), gaussian(random), gaussian(random));
  tree::Octree tree;
  s.p.permute(tree.build(s.p.position));
  tree::find_neighbours(tree, s.p.position, s.p.smoothing_length, s.lists);
  return s;
}

void set_pressure(Particles& p) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.pressure[i] = 0.4 * p.density[i] * p.density[i];  // K rho^2
    p.sound_speed[i] = std::sqrt(0.8 * p.density[i]);
  }
}

// Omega for the grad-h forms: spread over [0.8, 1.2], as a clustered gas gives (the pair terms
// do not care where it came from).
void set_omega(Particles& p, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> spread(0.8, 1.2);
  for (double& omega : p.omega) omega = spread(random);
}

using hydro::Formulation;

// Summation round-off: each lane adds ~N/8 terms and the lanes are then added, against one
// running sum; both are within ~N eps of the exact sum of |terms|. N here is ~60, so 1e-13 of
// the sum of magnitudes bounds it with a margin of ten.
constexpr double round_off = 1e-13;
// One pair's terms: the same operations in the same order, but the compiler may fuse a multiply
// and an add (GCC contracts by default) in one form and not the other, a few ulp of the
// magnitudes involved each time over some twenty operations. v_ij . r_ij and v_ij . grad W
// cancel, so the bound is relative to their terms' magnitudes (PairScales), not to the result;
// and the kernels' h - r cancels near the edge of the support, which multiplies a difference in
// r by h / (h - r) (PairScales::edge).
constexpr double pair_round_off = 1e-14;

// What a pair's mu and heating are made of, in magnitude: mu with |v_ij| |r_ij| for v_ij . r_ij,
// the heating with |v_ij| |grad W| and that mu.
struct PairScales {
  double mu = 0, energy_rate = 0, edge = 1;
};
// With grad-h the pair's gradients are those at h_i and h_j, and P_i / rho_i^2 is divided by
// Omega_i: the scales take the larger gradient and that division.
template <class Kernel, Formulation form = Formulation::thesis>
PairScales pair_scales(const Particles& p, std::size_t i, std::size_t j, const hydro::Viscosity& visc) {
  const Vec3 r = p.position[i] - p.position[j];
  const double r2 = r.squaredNorm();
  const double v = (p.velocity[i] - p.velocity[j]).norm();
  const double h = std::max(p.smoothing_length[i], p.smoothing_length[j]);
  double grad = std::abs(Kernel::gradient_factor(r2, h)) * r.norm();
  double pressure_i = p.pressure[i] / (p.density[i] * p.density[i]);
  if constexpr (form == Formulation::grad_h) {
    grad = std::max(std::abs(Kernel::gradient_factor(r2, p.smoothing_length[i])),
                    std::abs(Kernel::gradient_factor(r2, p.smoothing_length[j]))) * r.norm();
    pressure_i /= p.omega[i];
  }
  PairScales s;
  // With the reconstruction, v_ij . r_ij loses up to (s_i + s_j) / 2, each s of size |G| r^2.
  double approach = v * r.norm();
  if (visc.reconstruct_velocity)
    approach += r2 * (p.velocity_gradient[i].norm() + p.velocity_gradient[j].norm());
  s.mu = h * approach / (r2 + visc.eta2 * h * h);
  const double pi = (visc.alpha * s.mu * 0.5 * (p.sound_speed[i] + p.sound_speed[j]) +
                     visc.beta * s.mu * s.mu) /
                    (0.5 * (p.density[i] + p.density[j]));
  s.energy_rate = (pressure_i + 0.5 * pi) * v * grad;
  const double h_near = form == Formulation::grad_h
                            ? std::min(p.smoothing_length[i], p.smoothing_length[j]) : h;
  s.edge = 1 + h / std::max((r.norm() < h_near ? h_near : h) - r.norm(), 1e-300);
  return s;
}

template <class Kernel>
void expect_same_density(std::size_t n, std::uint64_t seed) {
  const Cloud c = cloud(n, seed);
  Particles scalar = c.p, lanes = c.p;
  hydro::compute_density_scalar<Kernel>(scalar, c.lists);
  hydro::compute_density<Kernel>(lanes, c.lists);
  for (std::size_t i = 0; i < n; ++i) {
    // Every term is positive (or zero): the density itself is the sum of magnitudes.
    ASSERT_NEAR(lanes.density[i], scalar.density[i], round_off * scalar.density[i])
        << Kernel::name << " particle " << i;
    ASSERT_EQ(lanes.neighbour_count[i], scalar.neighbour_count[i]) << i;
  }
}

TEST(HydroLanes, DensityEqualsTheScalarSumToRoundOff) {
  expect_same_density<kernels::Poly6>(3000, 1);
  expect_same_density<kernels::Spiky>(3000, 2);
  expect_same_density<kernels::CubicSpline>(3000, 3);
  expect_same_density<kernels::WendlandC2>(3000, 10);
  expect_same_density<kernels::WendlandC4>(3000, 11);
}

// The conductivity's part of a pair's heating in magnitude, alpha_u v_sig^u |u_i - u_j| |F_ij| /
// rho_ij (forces.hpp): its own operations round on it, not on the pressure terms.
template <class Kernel>
double conduction_scale(const Particles& p, std::size_t i, std::size_t j,
                        const hydro::Viscosity& visc) {
  if (visc.conductivity == 0) return 0;
  const double r2 = (p.position[i] - p.position[j]).squaredNorm();
  const double h = std::max(p.smoothing_length[i], p.smoothing_length[j]);
  const double rho = 0.5 * (p.density[i] + p.density[j]);
  return visc.conductivity * std::sqrt(std::abs(p.pressure[i] - p.pressure[j]) / rho) *
         std::abs(p.internal_energy[i] - p.internal_energy[j]) *
         std::abs(Kernel::gradient_factor(r2, h)) * std::sqrt(r2) / rho;
}

// A viscosity switch's alpha_i (between its floor 0.1 and cap 1) and internal energies spread
// over a factor 4, for the switch's and the conductivity's terms.
void set_dissipation(Particles& p, std::uint64_t seed) {
  std::mt19937_64 random(seed + 11);
  std::uniform_real_distribution<double> alpha(0.1, 1.0), energy(0.5, 2.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.viscosity_alpha[i] = alpha(random);
    p.internal_energy[i] = energy(random);
  }
}

// The scale of each sum: sum_j m_j |term_j|, from the scalar pair terms.
template <class Kernel, Formulation form = Formulation::thesis>
void expect_same_forces(std::size_t n, std::uint64_t seed, const ActiveSet* active,
                        const hydro::Viscosity& visc = {}) {
  Cloud c = cloud(n, seed);
  hydro::compute_density_scalar<kernels::Poly6>(c.p, c.lists);
  set_pressure(c.p);
  set_omega(c.p, seed + 50);
  set_dissipation(c.p, seed);
  if (visc.reconstruct_velocity) hydro::compute_velocity_gradient<Kernel>(c.p, c.lists);
  Particles scalar = c.p, lanes = c.p;
  hydro::compute_hydro_forces_scalar<Kernel, form>(scalar, c.lists, visc, active);
  hydro::compute_hydro_forces<Kernel, form>(lanes, c.lists, visc, active);
  const Particles& p = scalar;
  std::size_t checked = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (active && !active->contains(i)) continue;
    ++checked;
    double acceleration_scale = 0, energy_scale = 0, divergence_scale = 0, mu_scale = 0;
    for (const std::uint32_t j : c.lists.of(i)) {
      const hydro::PairTerms t =
          hydro::pair_terms<Kernel, form>(hydro::side_of(p, i, visc), hydro::side_of(p, j, visc),
                                          visc);
      const PairScales scales = pair_scales<Kernel, form>(p, i, j, visc);
      acceleration_scale += p.mass[j] * t.acceleration.norm();
      energy_scale += p.mass[j] * (scales.energy_rate + conduction_scale<Kernel>(p, i, j, visc));
      divergence_scale += p.mass[j] * scales.energy_rate / std::max(
          p.pressure[i] / (p.density[i] * p.density[i]), 1e-300);  // |v| |grad W| at least
      mu_scale = std::max(mu_scale, scales.mu);
    }
    ASSERT_LE((lanes.acceleration[i] - p.acceleration[i]).norm(), round_off * acceleration_scale)
        << Kernel::name << " particle " << i;
    ASSERT_LE(std::abs(lanes.internal_energy_rate[i] - p.internal_energy_rate[i]),
              round_off * energy_scale) << i;
    ASSERT_LE(std::abs(lanes.velocity_divergence[i] - p.velocity_divergence[i]),
              round_off * divergence_scale / p.density[i]) << i;
    // A maximum adds no round-off: only the pair's own few ulp (see the test below).
    ASSERT_NEAR(lanes.max_mu[i], p.max_mu[i], pair_round_off * mu_scale) << i;
  }
  EXPECT_GT(checked, 0u);
}

TEST(HydroLanes, ForcesEqualTheScalarSumsToRoundOff) {
  expect_same_forces<kernels::Spiky>(3000, 4, nullptr);
  expect_same_forces<kernels::Poly6>(3000, 5, nullptr);
  expect_same_forces<kernels::CubicSpline>(3000, 6, nullptr);
  expect_same_forces<kernels::WendlandC2>(3000, 12, nullptr);
  expect_same_forces<kernels::WendlandC4>(3000, 13, nullptr);
}

TEST(HydroLanes, GradHForcesEqualTheScalarSumsToRoundOff) {
  expect_same_forces<kernels::Spiky, Formulation::grad_h>(3000, 14, nullptr);
  expect_same_forces<kernels::Poly6, Formulation::grad_h>(3000, 15, nullptr);
  expect_same_forces<kernels::CubicSpline, Formulation::grad_h>(3000, 16, nullptr);
  expect_same_forces<kernels::WendlandC2, Formulation::grad_h>(3000, 17, nullptr);
  expect_same_forces<kernels::WendlandC4, Formulation::grad_h>(3000, 18, nullptr);
  ActiveSet active;
  active.select(3000, [](std::size_t i) { return i % 5 == 1; });
  expect_same_forces<kernels::WendlandC4, Formulation::grad_h>(3000, 19, &active);
}

// The grad-h solve of h, rho and Omega (hydro/grad_h.hpp) in lanes against the scalar solve:
// both take the same Newton and bisection steps from sums that differ by round-off, so h and
// rho agree to round-off (h to 1e-12: each step's h moves by round-off of the sums it came
// from, and the last steps converge quadratically), Omega - 1 to round-off of the sum of
// |h / (3 rho) m_j dW/dh| it is made of, and both flag the same particles as needing a wider
// search. The cloud's h spread over a factor 3 puts many roots past their list's radius.
template <class Kernel>
void expect_same_solve(std::size_t n, std::uint64_t seed) {
  const Cloud c = cloud(n, seed);
  Particles scalar = c.p, lanes = c.p;
  std::vector<double> radius_scalar = c.p.smoothing_length, radius_lanes = radius_scalar;
  std::vector<char> beyond_scalar(n), beyond_lanes(n);
  const hydro::GradHSettings settings{.eta = hydro::support_factor(100)};
  const hydro::SolveOutcome a = hydro::solve_density_grad_h_scalar<Kernel>(
      scalar, c.lists, {radius_scalar, beyond_scalar}, settings);
  const hydro::SolveOutcome b =
      hydro::solve_density_grad_h<Kernel>(lanes, c.lists, {radius_lanes, beyond_lanes}, settings);
  EXPECT_EQ(a.beyond_list, b.beyond_list) << Kernel::name;
  EXPECT_GT(a.beyond_list, 0u) << Kernel::name;
  EXPECT_LT(a.beyond_list, n) << Kernel::name;
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(beyond_lanes[i], beyond_scalar[i]) << Kernel::name << " particle " << i;
    const double h = scalar.smoothing_length[i];
    ASSERT_NEAR(lanes.smoothing_length[i], h, 1e-12 * h) << Kernel::name << " particle " << i;
    ASSERT_NEAR(lanes.density[i], scalar.density[i], 1e-12 * scalar.density[i]) << i;
    double omega_scale = 0;
    for (const std::uint32_t j : c.lists.of(i))
      omega_scale += c.p.mass[j] * std::abs(Kernel::h_derivative(
                                       (c.p.position[j] - c.p.position[i]).squaredNorm(), h));
    omega_scale = 1 + h / (3 * scalar.density[i]) * (omega_scale + c.p.mass[i] *
                                                     std::abs(Kernel::h_derivative(0.0, h)));
    ASSERT_NEAR(lanes.omega[i], scalar.omega[i], 1e-12 * omega_scale) << i;
    ASSERT_EQ(lanes.neighbour_count[i], scalar.neighbour_count[i]) << i;
  }
}

TEST(HydroLanes, GradHSolveEqualsTheScalarSolveToRoundOff) {
  expect_same_solve<kernels::Poly6>(3000, 20);
  expect_same_solve<kernels::CubicSpline>(3000, 21);
  expect_same_solve<kernels::WendlandC2>(3000, 22);
  expect_same_solve<kernels::WendlandC4>(3000, 23);
}

// With a viscosity switch (alpha_ij from each particle's alpha_i; pair_scales' alpha = 1 is the
// largest) and artificial conductivity (alpha_u = 1, Price 2008): the same bounds.
TEST(HydroLanes, ForcesWithASwitchAndConductivityEqualTheScalarSums) {
  hydro::Viscosity visc;
  visc.per_particle_alpha = true;
  visc.conductivity = 1.0;
  expect_same_forces<kernels::CubicSpline>(3000, 14, nullptr, visc);
  expect_same_forces<kernels::WendlandC4>(3000, 15, nullptr, visc);
  ActiveSet active;
  active.select(3000, [](std::size_t i) { return i % 5 == 2; });
  expect_same_forces<kernels::Spiky>(3000, 16, &active, visc);
}

// With the viscosity's velocity reconstruction (the gradients of the cloud's random velocities:
// limiters anywhere between 0 and 1): the same bounds, mu's scale widened by the slopes.
TEST(HydroLanes, ForcesWithVelocityReconstructionEqualTheScalarSums) {
  hydro::Viscosity visc;
  visc.reconstruct_velocity = true;
  visc.per_particle_alpha = true;
  expect_same_forces<kernels::Spiky>(3000, 17, nullptr, visc);
  expect_same_forces<kernels::WendlandC4, Formulation::grad_h>(3000, 18, nullptr, visc);
  ActiveSet active;
  active.select(3000, [](std::size_t i) { return i % 3 == 1; });
  expect_same_forces<kernels::CubicSpline>(3000, 19, &active, visc);
}

TEST(HydroLanes, ForcesOnAnActiveSubsetEqualTheScalarSums) {
  ActiveSet active;
  active.select(3000, [](std::size_t i) { return i % 7 == 3; });
  expect_same_forces<kernels::Spiky>(3000, 8, &active);
}

// Each kernel's lane form against its scalar form, from the centre to beyond the support and
// at several h: the same operations in the same order, so they differ only where the compiler
// fused a multiply and an add in one form and not the other, one rounding of an intermediate
// each time. Every kernel's intermediates are within a factor ~4 of its value or gradient
// (the cubic spline's 1 - 6u^2 (1 - u) >= 1/4 on its inner branch; the Wendland polynomials'
// terms are all positive), so 16 ulp of the result bounds a few such roundings. Poly6 alone
// forms h^2 - r^2, where a fused h h - r^2 in one form keeps the rounding of h^2 that the other
// makes: that difference is multiplied by h^2 / (h^2 - r^2) near the edge of the support.
template <class Kernel>
constexpr bool cancels_squares = std::is_same_v<Kernel, kernels::Poly6>;

template <class Kernel>
void expect_lanes_equal_scalar() {
  using D = simd::Double8;
  constexpr double ulp = 0x1p-52;
  int compared = 0;
  for (const double h : {1e-3, 0.37, 1.0, 6.4e6})
    for (int k = 0; k < 1100; k += 8) {
      alignas(64) double r2[8], hs[8], value[8], gradient[8], h_derivative[8];
      for (int l = 0; l < 8; ++l) {
        const double r = (k + l) * 1e-3 * h;  // u from 0 to 1.107, u = 1 among them
        r2[l] = r * r;
        hs[l] = h;
      }
      kernels::Lanes<Kernel>::value(D::load(r2), D::load(hs)).store(value);
      kernels::Lanes<Kernel>::gradient_factor(D::load(r2), D::load(hs)).store(gradient);
      kernels::Lanes<Kernel>::h_derivative(D::load(r2), D::load(hs)).store(h_derivative);
      for (int l = 0; l < 8; ++l) {
        const double w = Kernel::value(r2[l], h), g = Kernel::gradient_factor(r2[l], h);
        const double edge =
            cancels_squares<Kernel> && r2[l] < h * h ? 1 + 3 * h * h / (h * h - r2[l]) : 1.0;
        ASSERT_NEAR(value[l], w, 16 * ulp * edge * std::abs(w))
            << Kernel::name << " r2=" << r2[l] << " h=" << h;
        ASSERT_NEAR(gradient[l], g, 16 * ulp * edge * std::abs(g))
            << Kernel::name << " r2=" << r2[l] << " h=" << h;
        // dW/dh = -(3 W + r dW/dr) / h changes sign inside the support: its few ulp are of the
        // two terms' size, not of the result's.
        const double terms = (3 * std::abs(w) + r2[l] * std::abs(g)) / h;
        ASSERT_NEAR(h_derivative[l], Kernel::h_derivative(r2[l], h), 16 * ulp * edge * terms)
            << Kernel::name << " r2=" << r2[l] << " h=" << h;
        ++compared;
      }
    }
  EXPECT_GT(compared, 4000);
}

TEST(KernelLanes, EveryKernelsLaneFormIsItsScalarFormToAFewUlp) {
  expect_lanes_equal_scalar<kernels::Poly6>();
  expect_lanes_equal_scalar<kernels::Spiky>();
  expect_lanes_equal_scalar<kernels::CubicSpline>();
  expect_lanes_equal_scalar<kernels::WendlandC2>();
  expect_lanes_equal_scalar<kernels::WendlandC4>();
}

// One pair's terms, lane by lane, are the scalar form's to a few ulp: the loops differ
// otherwise only in the order of their sums.
TEST(HydroLanes, EachPairTermIsTheScalarTermToAFewUlp) {
  Cloud s = cloud(2000, 9);
  hydro::compute_density_scalar<kernels::Poly6>(s.p, s.lists);
  set_pressure(s.p);
  set_dissipation(s.p, 9);
  hydro::Viscosity visc;  // with the switch's alpha_i and the conductivity, every term on
  visc.per_particle_alpha = true;
  visc.conductivity = 1.0;
  const Particles& p = s.p;
  using D = simd::Double8;
  auto lane_of = [](std::size_t i, const Particles& q) {
    return hydro::PairLanes{D::broadcast(q.position[i].x()), D::broadcast(q.position[i].y()),
                            D::broadcast(q.position[i].z()), D::broadcast(q.velocity[i].x()),
                            D::broadcast(q.velocity[i].y()), D::broadcast(q.velocity[i].z()),
                            D::broadcast(q.smoothing_length[i]), D::broadcast(q.density[i]),
                            D::broadcast(q.pressure[i]), D::broadcast(q.sound_speed[i]),
                            D::broadcast(q.viscosity_alpha[i]),
                            D::broadcast(q.internal_energy[i])};
  };
  int compared = 0;
  for (std::size_t i = 0; i < p.size(); i += 97)
    for (const std::uint32_t j : s.lists.of(i)) {
      const hydro::PairTerms t =
          hydro::pair_terms<kernels::Spiky>(hydro::side_of(p, i, visc), hydro::side_of(p, j, visc),
                                            visc);
      const hydro::PairTermLanes l =
          hydro::pair_term_lanes<kernels::Spiky>(lane_of(i, p), lane_of(j, p), visc);
      alignas(64) double ax[8], energy[8], mu[8];
      l.ax.store(ax);
      l.energy_rate.store(energy);
      l.mu.store(mu);
      const PairScales scales = pair_scales<kernels::Spiky>(p, i, j, visc);
      ASSERT_NEAR(ax[0], t.acceleration.x(), pair_round_off * scales.edge * t.acceleration.norm())
          << i << " " << j;
      ASSERT_NEAR(energy[0], t.energy_rate,
                  pair_round_off * scales.edge *
                      (scales.energy_rate + conduction_scale<kernels::Spiky>(p, i, j, visc)))
          << i << " " << j;
      ASSERT_NEAR(mu[0], t.mu, pair_round_off * scales.mu) << i << " " << j;
      ++compared;
    }
  EXPECT_GT(compared, 100);
}

}  // namespace
}  // namespace sphlab
