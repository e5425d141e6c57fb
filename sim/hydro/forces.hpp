#pragma once

#include <array>
#include <cmath>

#include "sim/core/active_set.hpp"
#include "sim/core/domain.hpp"
#include "sim/core/parallel.hpp"
#include "sim/core/particles.hpp"
#include "sim/core/simd.hpp"
#include "sim/hydro/grad_h.hpp"
#include "sim/kernels/kernel_choice.hpp"
#include "sim/kernels/kernel_lanes.hpp"
#include "sim/tree/neighbours.hpp"

namespace sphlab::hydro {

// Monaghan (1989) artificial viscosity parameters, thesis eq. (30)-(31), and the other
// dissipation terms the pair loop adds: a viscosity switch's per-particle alpha and artificial
// conductivity (Price 2008). The defaults are the thesis's: constant alpha, no conductivity.
struct Viscosity {
  double alpha = 1.0;  // shear and bulk, dominant at low speeds (with a switch: its alpha_max)
  double beta = 2.0;   // von Neumann-Richtmyer, dominant in strong shocks
  double eta2 = 0.01;  // keeps mu finite as r -> 0
  // A switch (viscosity_switch.hpp) is on: each particle's alpha_i is in
  // Particles::viscosity_alpha and a pair takes alpha_ij = (alpha_i + alpha_j) / 2.
  bool per_particle_alpha = false;
  double conductivity = 0;  // Price (2008)'s alpha_u; 0: no artificial conductivity
  // mu_ij from the velocities reconstructed to the pair's midpoint (reconstructed_approach):
  // Particles::velocity_gradient must hold each particle's (grad v).
  bool reconstruct_velocity = false;
};

// What one particle of a pair needs to know about itself.
struct PairSide {
  Vec3 position;
  Vec3 velocity;
  double smoothing_length;
  double density;
  double pressure;
  double sound_speed;
  double alpha;            // the viscosity's alpha_i (Viscosity::alpha without a switch)
  double internal_energy;  // specific, for the conductivity
  double omega = 1;        // Omega_i, Formulation::grad_h only (hydro/grad_h.hpp)
  const Mat3* velocity_gradient = nullptr;  // Viscosity::reconstruct_velocity only
};

// What particle i receives from neighbour j, per unit mass of j.
struct PairTerms {
  Vec3 acceleration;    // thesis eq. (32)
  double energy_rate;   // thesis eq. (33) + (34)
  double divergence;    // thesis eq. (57), times rho_i
  double mu;            // thesis eq. (31)
};

// With a switch, beta scales with alpha as Morris & Monaghan (1997) set it (beta = 2 alpha for
// the thesis's alpha = 1, beta = 2): beta_ij = beta alpha_ij / alpha_max. In a shear flow half
// the pairs approach and mu_ij is of order the shear speed, so an unscaled beta mu^2 term would
// be the thesis's full viscosity wherever the flow shears, switch or not. Without a switch the
// factor is 1 (beta as given).
inline double switched_fraction(double alpha_ij, const Viscosity& visc) {
  if (!visc.per_particle_alpha) return 1.0;
  return visc.alpha > 0 ? alpha_ij / visc.alpha : 0.0;
}

// The viscosity's v_ij . x_ij with each velocity reconstructed linearly to the pair's midpoint,
// slope-limited (Frontiere, Raskin & Owen 2017, J. Comput. Phys. 332, 160; Rosswog 2020,
// MNRAS 498, 4230):
//   v_i -> v_i - Phi_ij (grad v)_i x_ij / 2,   v_j -> v_j + Phi_ij (grad v)_j x_ij / 2,
//   s_i = x_ij . (grad v)_i x_ij,   Phi_ij = max(0, min(1, 4 A / (1 + A)^2)),  A = s_i / s_j,
// van Leer (1974)'s limiter, 4 s_i s_j / (s_i + s_j)^2 where s_i s_j > 0 (it never exceeds 1)
// and 0 otherwise. A linear velocity field (a uniform infall, a shear, a rotation) then has
// v_ij . x_ij = 0 between every pair and meets no viscosity, while across a shock the two
// slopes differ and the limiter hands the jump back. s_i, s_j and Phi_ij are even in x_ij and
// symmetric in i and j, so mu_ij stays symmetric and the pair terms antisymmetric: momentum
// and energy are conserved as before (the heating keeps the true v_ij . grad W).
inline double reconstructed_approach(double v_dot_r, const Vec3& r_ij, const Mat3& gradient_i,
                                     const Mat3& gradient_j) {
  const double s_i = r_ij.dot(gradient_i * r_ij), s_j = r_ij.dot(gradient_j * r_ij);
  const double product = s_i * s_j;
  const double limiter = product > 0 ? 4 * product / ((s_i + s_j) * (s_i + s_j)) : 0.0;
  return v_dot_r - 0.5 * limiter * (s_i + s_j);
}

// One pair, with the symmetric kernel gradient grad_i W(r_ij, h_ij), h_ij = max(h_i, h_j):
//   mu_ij   = h_ij v_ij.r_ij / (r_ij^2 + eta^2 h_ij^2)  if v_ij.r_ij < 0, else 0        (31)
//             (v_ij.r_ij reconstructed_approach()'s with Viscosity::reconstruct_velocity)
//   Pi_ij   = (-alpha mu_ij (c_i + c_j)/2 + beta mu_ij^2) / ((rho_i + rho_j)/2)         (30)
//   dv_i/dt = -sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2 + Pi_ij) grad_i W                   (32)
//   du_i/dt =  sum_j m_j (P_i/rho_i^2 + Pi_ij/2) v_ij . grad_i W                        (33, 34)
// Eq. (29) writes the viscous acceleration with a factor 1/2; eq. (32), used here, has none, and
// the 1/2 belongs to the energy equation (33), where it splits the heat between i and j. With
// these forms the pair terms cancel exactly in the total energy E_kin + E_int. r_ij is taken
// through `boundary`: the minimum image in a periodic box (sim/core/domain.hpp).
//
// Formulation::grad_h (Springel & Hernquist 2002; Price 2012, §2.4) gives each side its own
// kernel and Omega (hydro/grad_h.hpp), F_i = (dW/dr)/r at h_i, F_j at h_j, and the viscosity
// the mean gradient F_ij = (F_i + F_j) / 2 (Monaghan 1997's symmetrisation):
//   dv_i/dt = -sum_j m_j [P_i/(Omega_i rho_i^2) F_i + P_j/(Omega_j rho_j^2) F_j + Pi_ij F_ij] r_ij
//   du_i/dt =  sum_j m_j [P_i/(Omega_i rho_i^2) F_i + Pi_ij F_ij / 2] v_ij . r_ij
// and rho_i div v_i = -sum_j m_j F_i v_ij . r_ij / Omega_i, the rate of the density sum itself.
// With a viscosity switch alpha in (30) is alpha_ij = (alpha_i + alpha_j) / 2 and beta is
// beta alpha_ij / alpha_max (switched_fraction), both symmetric, so the pair terms stay
// antisymmetric (without one both sides carry Viscosity::alpha, and alpha_ij is
// that alpha exactly). With artificial conductivity (Price 2008, eq. 28, his signal speed for
// it after eq. 29) the heating gains
//   du_i/dt += sum_j m_j alpha_u v_sig^u (u_i - u_j) F_ij / rho_ij,
//   v_sig^u = sqrt(|P_i - P_j| / rho_ij),  rho_ij = (rho_i + rho_j)/2,  F_ij = r_ij^ . grad_i W,
// which is antisymmetric in i and j (F_ij <= 0 and symmetric): it carries heat from the hotter
// particle to the cooler one and conserves the total energy to round-off.
template <class GradientKernel = kernels::Spiky, Formulation form = Formulation::thesis,
          class Boundary = OpenSpace>
inline PairTerms pair_terms(const PairSide& i, const PairSide& j, const Viscosity& visc,
                            const Boundary& boundary = {}) {
  const Vec3 r_ij = boundary.separation(i.position - j.position);
  const double r2 = r_ij.squaredNorm();
  const double h_ij = std::max(i.smoothing_length, j.smoothing_length);
  const double f_i = form == Formulation::grad_h
                         ? GradientKernel::gradient_factor(r2, i.smoothing_length)
                         : GradientKernel::gradient_factor(r2, h_ij);
  const double f_j = form == Formulation::grad_h
                         ? GradientKernel::gradient_factor(r2, j.smoothing_length) : f_i;
  const Vec3 grad_w = r_ij * (form == Formulation::grad_h ? 0.5 * (f_i + f_j) : f_i);
  const Vec3 v_ij = i.velocity - j.velocity;
  const double v_dot_r = v_ij.dot(r_ij);
  const double approach =
      visc.reconstruct_velocity
          ? reconstructed_approach(v_dot_r, r_ij, *i.velocity_gradient, *j.velocity_gradient)
          : v_dot_r;
  const double mu = approach < 0 ? h_ij * approach / (r2 + visc.eta2 * h_ij * h_ij) : 0.0;
  const double alpha_ij = 0.5 * (i.alpha + j.alpha);
  const double beta_ij = visc.beta * switched_fraction(alpha_ij, visc);
  const double pi_ij = (-alpha_ij * mu * 0.5 * (i.sound_speed + j.sound_speed) +
                        beta_ij * mu * mu) /
                       (0.5 * (i.density + j.density));
  const double pressure_i = i.pressure / (i.density * i.density);
  const double pressure_j = j.pressure / (j.density * j.density);
  const double v_dot_grad = v_ij.dot(grad_w);
  // The conductivity's F_ij is the gradient the viscosity takes (the mean one with grad-h).
  double conduction = 0;
  if (visc.conductivity > 0) {
    const double rho_ij = 0.5 * (i.density + j.density);
    const double v_sig = std::sqrt(std::abs(i.pressure - j.pressure) / rho_ij);
    const double f_ij = (form == Formulation::grad_h ? 0.5 * (f_i + f_j) : f_i) * std::sqrt(r2);
    conduction =
        visc.conductivity * v_sig * (i.internal_energy - j.internal_energy) * f_ij / rho_ij;
  }
  if constexpr (form == Formulation::grad_h) {
    const double side_i = pressure_i / i.omega * f_i, side_j = pressure_j / j.omega * f_j;
    return {-(side_i + side_j) * r_ij - pi_ij * grad_w,
            side_i * v_dot_r + 0.5 * pi_ij * v_dot_grad + conduction, -v_dot_r * f_i / i.omega,
            mu};
  }
  return {-(pressure_i + pressure_j + pi_ij) * grad_w,
          (pressure_i + 0.5 * pi_ij) * v_dot_grad + conduction, -v_dot_grad, mu};
}

inline PairSide side_of(const Particles& p, std::size_t i, const Viscosity& visc = {}) {
  return {p.position[i],
          p.velocity[i],
          p.smoothing_length[i],
          p.density[i],
          p.pressure[i],
          p.sound_speed[i],
          visc.per_particle_alpha ? p.viscosity_alpha[i] : visc.alpha,
          p.internal_energy[i],
          p.omega.empty() ? 1.0 : p.omega[i],
          visc.reconstruct_velocity ? &p.velocity_gradient[i] : nullptr};
}

// Pressure and viscous accelerations, the heating rate, the velocity divergence and max |mu_ij|
// for every particle, or every active one (gather: each particle sums over its own neighbour
// list). Overwrites acceleration and internal_energy_rate; gravity is added afterwards.
//
// The reference form: pair_terms() one neighbour at a time.
template <class GradientKernel = kernels::Spiky, Formulation form = Formulation::thesis,
          class Boundary = OpenSpace>
void compute_hydro_forces_scalar(Particles& p, const tree::NeighbourLists& neighbours,
                                 const Viscosity& visc, const ActiveSet* active = nullptr,
                                 const Boundary& boundary = {}) {
  const auto n = static_cast<std::ptrdiff_t>(loop_count(active, p.size()));
#pragma omp parallel for schedule(dynamic, 256) if (n > heavy_parallel_threshold)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    const std::size_t i = particle_at(active, k);
    const PairSide self = side_of(p, i, visc);
    Vec3 acceleration = Vec3::Zero();
    double energy_rate = 0, divergence = 0, max_mu = 0;
    for (const std::uint32_t j : neighbours.of(i)) {
      const PairTerms t =
          pair_terms<GradientKernel, form>(self, side_of(p, j, visc), visc, boundary);
      const double m_j = p.mass[j];
      acceleration += m_j * t.acceleration;
      energy_rate += m_j * t.energy_rate;
      divergence += m_j * t.divergence;
      max_mu = std::max(max_mu, std::abs(t.mu));
    }
    p.acceleration[i] = acceleration;
    p.internal_energy_rate[i] = energy_rate;
    p.velocity_divergence[i] = divergence / self.density;
    p.max_mu[i] = max_mu;
  }
}

// What the vector loop needs of particle i, or of eight neighbours, one lane each.
struct PairLanes {
  simd::Double8 x, y, z, vx, vy, vz, smoothing_length, density, pressure, sound_speed, alpha,
      internal_energy;
  simd::Double8 omega = simd::Double8::broadcast(1.0);  // Formulation::grad_h only
};

// pair_terms() in eight lanes, with the same operations in the same order (kernel gradients
// from kernels/kernel_lanes.hpp), so that each lane is the scalar form's to a few ulp: thesis
// eq. (30)-(34) and (57) as written above pair_terms().
struct PairTermLanes {
  simd::Double8 ax, ay, az, energy_rate, divergence, mu;
};

// A particle's (grad v) in lanes, element (a, b) at [3 a + b], for reconstructed_approach.
using GradientLanes = std::array<simd::Double8, 9>;

// x . G x in the order of Eigen's r.dot(G * r): (G r)_a first, then the dot product.
inline simd::Double8 quadratic_form(const GradientLanes& g, const simd::Double8& rx,
                                    const simd::Double8& ry, const simd::Double8& rz) {
  const auto row = [&](int a) { return g[3 * a] * rx + g[3 * a + 1] * ry + g[3 * a + 2] * rz; };
  return rx * row(0) + ry * row(1) + rz * row(2);
}

// reconstructed_approach() lane by lane.
inline simd::Double8 reconstructed_approach_lanes(const simd::Double8& v_dot_r,
                                                  const simd::Double8& rx, const simd::Double8& ry,
                                                  const simd::Double8& rz,
                                                  const GradientLanes& gradient_i,
                                                  const GradientLanes& gradient_j) {
  using D = simd::Double8;
  const D s_i = quadratic_form(gradient_i, rx, ry, rz),
          s_j = quadratic_form(gradient_j, rx, ry, rz);
  const D product = s_i * s_j, sum = s_i + s_j;
  const D limiter =
      zero_unless(greater(product, D::zero()), D::broadcast(4.0) * product / (sum * sum));
  return v_dot_r - D::broadcast(0.5) * limiter * sum;
}
template <class GradientKernel, Formulation form = Formulation::thesis, class Boundary = OpenSpace>
inline PairTermLanes pair_term_lanes(const PairLanes& i, const PairLanes& j, const Viscosity& visc,
                                     const Boundary& boundary = {},
                                     const GradientLanes* gradient_i = nullptr,
                                     const GradientLanes* gradient_j = nullptr) {
  using D = simd::Double8;
  const D rx = boundary.component(i.x - j.x, 0), ry = boundary.component(i.y - j.y, 1);
  const D rz = boundary.component(i.z - j.z, 2);
  const D r2 = rx * rx + ry * ry + rz * rz;
  const D h_ij = max(j.smoothing_length, i.smoothing_length);  // std::max(h_i, h_j)'s value
  using Gradient = kernels::Lanes<GradientKernel>;
  const D f_i = form == Formulation::grad_h ? Gradient::gradient_factor(r2, i.smoothing_length)
                                            : Gradient::gradient_factor(r2, h_ij);
  const D f_j = form == Formulation::grad_h ? Gradient::gradient_factor(r2, j.smoothing_length)
                                            : f_i;
  const D factor = form == Formulation::grad_h ? D::broadcast(0.5) * (f_i + f_j) : f_i;
  const D gx = rx * factor, gy = ry * factor, gz = rz * factor;
  const D vx = i.vx - j.vx, vy = i.vy - j.vy, vz = i.vz - j.vz;
  const D v_dot_r = vx * rx + vy * ry + vz * rz;
  const D approach = visc.reconstruct_velocity ? reconstructed_approach_lanes(
                                                     v_dot_r, rx, ry, rz, *gradient_i, *gradient_j)
                                               : v_dot_r;
  const D mu = zero_unless(less(approach, D::zero()),
                           h_ij * approach / (r2 + D::broadcast(visc.eta2) * h_ij * h_ij));
  const D minus_one = D::broadcast(-1.0);  // x -> -x exactly, as the scalar form's negation
  const D alpha_ij = D::broadcast(0.5) * (i.alpha + j.alpha);
  // switched_fraction() lane by lane: beta alpha_ij / alpha_max with a switch, beta without.
  const D beta_ij =
      !visc.per_particle_alpha
          ? D::broadcast(visc.beta)
          : (visc.alpha > 0 ? D::broadcast(visc.beta) * (alpha_ij / D::broadcast(visc.alpha))
                            : D::zero());
  const D pi_ij = (minus_one * alpha_ij * mu * D::broadcast(0.5) * (i.sound_speed + j.sound_speed) +
                   beta_ij * mu * mu) /
                  (D::broadcast(0.5) * (i.density + j.density));
  const D pressure_i = i.pressure / (i.density * i.density);
  const D pressure_j = j.pressure / (j.density * j.density);
  const D v_dot_grad = vx * gx + vy * gy + vz * gz;
  D conduction = D::zero();
  if (visc.conductivity > 0) {
    const D rho_ij = D::broadcast(0.5) * (i.density + j.density);
    const D dp = i.pressure - j.pressure;
    const D v_sig = sqrt(max(dp, minus_one * dp) / rho_ij);
    const D f_ij = factor * sqrt(r2);
    conduction = D::broadcast(visc.conductivity) * v_sig *
                 (i.internal_energy - j.internal_energy) * f_ij / rho_ij;
  }
  if constexpr (form == Formulation::grad_h) {
    const D side_i = pressure_i / i.omega * f_i, side_j = pressure_j / j.omega * f_j;
    const D minus_sides = minus_one * (side_i + side_j);
    return {minus_sides * rx - pi_ij * gx, minus_sides * ry - pi_ij * gy,
            minus_sides * rz - pi_ij * gz,
            side_i * v_dot_r + D::broadcast(0.5) * pi_ij * v_dot_grad + conduction,
            minus_one * v_dot_r * f_i / i.omega, mu};
  }
  const D minus_s = minus_one * (pressure_i + pressure_j + pi_ij);
  return {minus_s * gx, minus_s * gy, minus_s * gz,
          (pressure_i + D::broadcast(0.5) * pi_ij) * v_dot_grad + conduction,
          minus_one * v_dot_grad, mu};
}

// compute_hydro_forces_scalar eight neighbours at a time: each batch of i's list gathers the
// neighbours' fields straight from the particle arrays (Morton order keeps them in few cache
// lines) and evaluates pair_term_lanes. Each pair term is the scalar form's to a few ulp and
// the sums add them in eight lane-wise partial sums, so the results differ from the scalar
// loop's by round-off only (bounds in test_hydro_lanes). The pair terms stay antisymmetric as
// the scalar ones are (r_ij, v_ij negate exactly; the rest is symmetric in i and j), so
// momentum and energy are conserved to round-off as before.
template <class GradientKernel = kernels::Spiky, Formulation form = Formulation::thesis,
          class Boundary = OpenSpace>
void compute_hydro_forces(Particles& p, const tree::NeighbourLists& neighbours,
                          const Viscosity& visc, const ActiveSet* active = nullptr,
                          const Boundary& boundary = {}) {
  using D = simd::Double8;
  using Index = simd::Index8;
  const double* const position = p.position.data()->data();
  const double* const velocity = p.velocity.data()->data();
  const double* const h = p.smoothing_length.data();
  const double* const rho = p.density.data();
  const double* const pressure = p.pressure.data();
  const double* const sound_speed = p.sound_speed.data();
  const double* const mass = p.mass.data();
  // The switch's and the conductivity's fields are read only when they are on.
  const double* const alpha = visc.per_particle_alpha ? p.viscosity_alpha.data() : nullptr;
  const double* const energy = p.internal_energy.data();
  const bool conducting = visc.conductivity > 0;
  // Eigen's Mat3 is column-major: element (a, b) of particle j at 9 j + a + 3 b.
  const double* const gradient =
      visc.reconstruct_velocity ? p.velocity_gradient.data()->data() : nullptr;
  const auto n = static_cast<std::ptrdiff_t>(loop_count(active, p.size()));
#pragma omp parallel for schedule(dynamic, 256) if (n > heavy_parallel_threshold)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    const std::size_t i = particle_at(active, k);
    PairLanes self{D::broadcast(position[3 * i]),     D::broadcast(position[3 * i + 1]),
                         D::broadcast(position[3 * i + 2]), D::broadcast(velocity[3 * i]),
                         D::broadcast(velocity[3 * i + 1]), D::broadcast(velocity[3 * i + 2]),
                         D::broadcast(h[i]),                D::broadcast(rho[i]),
                         D::broadcast(pressure[i]),         D::broadcast(sound_speed[i]),
                         D::broadcast(alpha ? alpha[i] : visc.alpha),
                         D::broadcast(energy[i])};
    if constexpr (form == Formulation::grad_h) self.omega = D::broadcast(p.omega[i]);
    GradientLanes self_gradient{}, other_gradient{};  // read only when reconstructing
    if (gradient)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          self_gradient[3 * a + b] = D::broadcast(gradient[9 * i + a + 3 * b]);
    D ax = D::zero(), ay = D::zero(), az = D::zero();
    D energy_rate = D::zero(), divergence = D::zero(), max_mu = D::zero();
    const auto list = neighbours.of(i);
    for (std::size_t b = 0; b < list.size(); b += 8) {
      const simd::Mask valid = simd::first_lanes(list.size() - b);
      const Index j = Index::load(valid, list.data() + b);
      const Index j3 = times(j, 3);
      PairLanes other{D::gather(valid, position, j3),     D::gather(valid, position + 1, j3),
                            D::gather(valid, position + 2, j3), D::gather(valid, velocity, j3),
                            D::gather(valid, velocity + 1, j3), D::gather(valid, velocity + 2, j3),
                            D::gather(valid, h, j),             D::gather(valid, rho, j),
                            D::gather(valid, pressure, j),      D::gather(valid, sound_speed, j),
                            alpha ? D::gather(valid, alpha, j) : D::broadcast(visc.alpha),
                            conducting ? D::gather(valid, energy, j) : D::zero()};
      if constexpr (form == Formulation::grad_h) other.omega = D::gather(valid, p.omega.data(), j);
      if (gradient) {
        const Index j9 = times(j, 9);
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b)
            other_gradient[3 * a + b] = D::gather(valid, gradient + a + 3 * b, j9);
      }
      const PairTermLanes t = pair_term_lanes<GradientKernel, form>(
          self, other, visc, boundary, &self_gradient, &other_gradient);
      // Unused lanes hold 0/0 from their zero fields: masked out of every sum.
      const D m_j = D::gather(valid, mass, j);
      ax = ax + zero_unless(valid, m_j * t.ax);
      ay = ay + zero_unless(valid, m_j * t.ay);
      az = az + zero_unless(valid, m_j * t.az);
      energy_rate = energy_rate + zero_unless(valid, m_j * t.energy_rate);
      divergence = divergence + zero_unless(valid, m_j * t.divergence);
      // |mu| = -mu: mu is zero or negative (approaching pairs only), eq. (31).
      max_mu = max(zero_unless(valid, D::broadcast(-1.0) * t.mu), max_mu);
    }
    const auto [sum_x, sum_y, sum_z, sum_energy] = reduce_add4(ax, ay, az, energy_rate);
    p.acceleration[i] = Vec3(sum_x, sum_y, sum_z);
    p.internal_energy_rate[i] = sum_energy;
    p.velocity_divergence[i] = reduce_add(divergence) / rho[i];
    alignas(64) double lanes[8];
    max_mu.store(lanes);
    double largest = 0;
    for (const double m : lanes) largest = std::max(largest, m);
    p.max_mu[i] = largest;
  }
}

// The same with the gradient kernel chosen at run time (PhysicsConfig's hydro.kernels.gradient),
// in the simulation's domain.
inline void compute_hydro_forces(kernels::KernelName gradient_kernel, Particles& p,
                                 const tree::NeighbourLists& neighbours, const Viscosity& visc,
                                 const ActiveSet* active = nullptr, const Domain& domain = {},
                                 Formulation form = Formulation::thesis) {
  kernels::with_kernel(gradient_kernel, [&]<class Kernel>(Kernel) {
    with_boundary(domain, [&](const auto& boundary) {
      if (form == Formulation::grad_h)
        compute_hydro_forces<Kernel, Formulation::grad_h>(p, neighbours, visc, active, boundary);
      else
        compute_hydro_forces<Kernel>(p, neighbours, visc, active, boundary);
    });
  });
}

}  // namespace sphlab::hydro
