#pragma once

#include <cmath>

#include <Eigen/LU>

#include "sim/core/active_set.hpp"
#include "sim/core/domain.hpp"
#include "sim/core/parallel.hpp"
#include "sim/core/particles.hpp"
#include "sim/kernels/kernel_choice.hpp"
#include "sim/tree/neighbours.hpp"

namespace sphlab::hydro {

// The velocity gradient each particle needs for the viscosity's velocity reconstruction
// (forces.hpp), exact for a linear velocity field on any particle arrangement: the plain SPH
// estimate sum_j m_j/rho_j (v_j - v_i) (x) grad_i W_ij is corrected by the matrix the same sum
// gives for the positions themselves (the linearly exact gradient of Price 2012, J. Comput.
// Phys. 231, 759, which Rosswog 2020, MNRAS 498, 4230, uses for the same purpose), with x_ij = x_i
// - x_j and grad_i W_ij = F_ij x_ij, F = (dW/dr)/r at h_i:
//   D_i = -sum_j m_j/rho_j F_ij v_ij (x) x_ij,   C_i = -sum_j m_j/rho_j F_ij x_ij (x) x_ij,
//   (grad v)_i = D_i C_i^-1,
// since for v = A x the first sum is A C_i. C_i is I for a continuum and symmetric positive
// definite for any neighbourhood that spans three dimensions. Where it does not (a particle
// with its neighbours nearly in a plane or a line: a free surface, a lone particle), C_i is
// not inverted and the estimate is the plain one normalised by C_i's mean eigenvalue, its
// trace / 3, which is what that sum is in a continuum.
// For the active particles only if `active` is given, the others keeping theirs from their
// last step (their velocity has drifted since, as their density has).
template <class GradientKernel, class Boundary = OpenSpace>
void compute_velocity_gradient(Particles& p, const tree::NeighbourLists& neighbours,
                               const ActiveSet* active = nullptr, const Boundary& boundary = {}) {
  // An optional field (core/particles.hpp): the first call allocates it.
  if (p.velocity_gradient.size() != p.size()) p.velocity_gradient.resize(p.size(), Mat3::Zero());
  const auto n = static_cast<std::ptrdiff_t>(loop_count(active, p.size()));
#pragma omp parallel for schedule(dynamic, 256) if (n > heavy_parallel_threshold)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    const std::size_t i = particle_at(active, k);
    const double h_i = p.smoothing_length[i];
    Mat3 d = Mat3::Zero(), c = Mat3::Zero();
    for (const std::uint32_t j : neighbours.of(i)) {
      const Vec3 x_ij = boundary.separation(p.position[i] - p.position[j]);
      const double weight =
          -p.mass[j] / p.density[j] * GradientKernel::gradient_factor(x_ij.squaredNorm(), h_i);
      d.noalias() += weight * (p.velocity[i] - p.velocity[j]) * x_ij.transpose();
      c.noalias() += weight * x_ij * x_ij.transpose();
    }
    // A determinant below 1e-3 of the continuum's (trace/3)^3: the neighbours span a slab
    // less than a tenth as thick as it is wide, and the inverse would amplify noise.
    const double mean_eigenvalue = c.trace() / 3;
    if (mean_eigenvalue > 0 && c.determinant() > 1e-3 * std::pow(mean_eigenvalue, 3))
      p.velocity_gradient[i] = d * c.inverse();
    else if (mean_eigenvalue > 0)
      p.velocity_gradient[i] = d / mean_eigenvalue;
    else
      p.velocity_gradient[i] = Mat3::Zero();
  }
}

// The same with the gradient kernel chosen at run time, in the simulation's domain.
inline void compute_velocity_gradient(kernels::KernelName gradient_kernel, Particles& p,
                                      const tree::NeighbourLists& neighbours,
                                      const ActiveSet* active = nullptr,
                                      const Domain& domain = {}) {
  kernels::with_kernel(gradient_kernel, [&]<class Kernel>(Kernel) {
    with_boundary(domain, [&](const auto& boundary) {
      compute_velocity_gradient<Kernel>(p, neighbours, active, boundary);
    });
  });
}

}  // namespace sphlab::hydro
