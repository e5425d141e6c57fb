#pragma once

#include <cmath>

#include "sim/core/active_set.hpp"
#include "sim/core/parallel.hpp"
#include "sim/core/particles.hpp"
#include "sim/kernels/kernel_choice.hpp"
#include "sim/tree/neighbours.hpp"

namespace sphlab::hydro {

// Monaghan (1989) artificial viscosity parameters, thesis eq. (30)-(31).
struct Viscosity {
  double alpha = 1.0;  // shear and bulk, dominant at low speeds
  double beta = 2.0;   // von Neumann-Richtmyer, dominant in strong shocks
  double eta2 = 0.01;  // keeps mu finite as r -> 0
};

// What one particle of a pair needs to know about itself.
struct PairSide {
  Vec3 position;
  Vec3 velocity;
  double smoothing_length;
  double density;
  double pressure;
  double sound_speed;
};

// What particle i receives from neighbour j, per unit mass of j.
struct PairTerms {
  Vec3 acceleration;    // thesis eq. (32)
  double energy_rate;   // thesis eq. (33) + (34)
  double divergence;    // thesis eq. (57), times rho_i
  double mu;            // thesis eq. (31)
};

// One pair, with the symmetric kernel gradient grad_i W(r_ij, h_ij), h_ij = max(h_i, h_j):
//   mu_ij   = h_ij v_ij.r_ij / (r_ij^2 + eta^2 h_ij^2)  if v_ij.r_ij < 0, else 0        (31)
//   Pi_ij   = (-alpha mu_ij (c_i + c_j)/2 + beta mu_ij^2) / ((rho_i + rho_j)/2)         (30)
//   dv_i/dt = -sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2 + Pi_ij) grad_i W                   (32)
//   du_i/dt =  sum_j m_j (P_i/rho_i^2 + Pi_ij/2) v_ij . grad_i W                        (33, 34)
// Eq. (29) writes the viscous acceleration with a factor 1/2; eq. (32), used here, has none, and
// the 1/2 belongs to the energy equation (33), where it splits the heat between i and j. With
// these forms the pair terms cancel exactly in the total energy E_kin + E_int.
template <class GradientKernel = kernels::Spiky>
inline PairTerms pair_terms(const PairSide& i, const PairSide& j, const Viscosity& visc) {
  const Vec3 r_ij = i.position - j.position;
  const double r2 = r_ij.squaredNorm();
  const double h_ij = std::max(i.smoothing_length, j.smoothing_length);
  const Vec3 grad_w = r_ij * GradientKernel::gradient_factor(r2, h_ij);
  const Vec3 v_ij = i.velocity - j.velocity;
  const double v_dot_r = v_ij.dot(r_ij);
  const double mu = v_dot_r < 0 ? h_ij * v_dot_r / (r2 + visc.eta2 * h_ij * h_ij) : 0.0;
  const double pi_ij = (-visc.alpha * mu * 0.5 * (i.sound_speed + j.sound_speed) +
                        visc.beta * mu * mu) /
                       (0.5 * (i.density + j.density));
  const double pressure_i = i.pressure / (i.density * i.density);
  const double pressure_j = j.pressure / (j.density * j.density);
  const double v_dot_grad = v_ij.dot(grad_w);
  return {-(pressure_i + pressure_j + pi_ij) * grad_w, (pressure_i + 0.5 * pi_ij) * v_dot_grad,
          -v_dot_grad, mu};
}

inline PairSide side_of(const Particles& p, std::size_t i) {
  return {p.position[i],  p.velocity[i], p.smoothing_length[i],
          p.density[i],   p.pressure[i], p.sound_speed[i]};
}

// Pressure and viscous accelerations, the heating rate, the velocity divergence and max |mu_ij|
// for every particle, or every active one (gather: each particle sums over its own neighbour
// list). Overwrites acceleration and internal_energy_rate; gravity is added afterwards.
template <class GradientKernel = kernels::Spiky>
void compute_hydro_forces(Particles& p, const tree::NeighbourLists& neighbours,
                          const Viscosity& visc, const ActiveSet* active = nullptr) {
  const auto n = static_cast<std::ptrdiff_t>(loop_count(active, p.size()));
#pragma omp parallel for schedule(dynamic, 256) if (n > heavy_parallel_threshold)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    const std::size_t i = particle_at(active, k);
    const PairSide self = side_of(p, i);
    Vec3 acceleration = Vec3::Zero();
    double energy_rate = 0, divergence = 0, max_mu = 0;
    for (const std::uint32_t j : neighbours.of(i)) {
      const PairTerms t = pair_terms<GradientKernel>(self, side_of(p, j), visc);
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

// The same with the gradient kernel chosen at run time (PhysicsConfig's hydro.kernels.gradient).
inline void compute_hydro_forces(kernels::KernelName gradient_kernel, Particles& p,
                                 const tree::NeighbourLists& neighbours, const Viscosity& visc,
                                 const ActiveSet* active = nullptr) {
  kernels::with_kernel(gradient_kernel, [&]<class Kernel>(Kernel) {
    compute_hydro_forces<Kernel>(p, neighbours, visc, active);
  });
}

}  // namespace sphlab::hydro
