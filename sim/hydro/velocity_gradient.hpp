#pragma once

#include <cmath>

#include <Eigen/LU>

#include "sim/core/active_set.hpp"
#include "sim/core/domain.hpp"
#include "sim/core/parallel.hpp"
#include "sim/core/particles.hpp"
#include "sim/core/simd.hpp"
#include "sim/kernels/kernel_choice.hpp"
#include "sim/kernels/kernel_lanes.hpp"
#include "sim/tree/neighbours.hpp"

namespace sphlab::hydro {

// (grad v) = D C^-1 where C spans three dimensions; below 1e-3 of the continuum's determinant
// (trace/3)^3 the neighbours fill a slab less than a tenth as thick as it is wide, the inverse
// would amplify noise, and the estimate is D over C's mean eigenvalue.
inline Mat3 corrected_gradient(const Mat3& d, const Mat3& c) {
  const double mean_eigenvalue = c.trace() / 3;
  if (mean_eigenvalue > 0 && c.determinant() > 1e-3 * std::pow(mean_eigenvalue, 3))
    return d * c.inverse();
  if (mean_eigenvalue > 0) return d / mean_eigenvalue;
  return Mat3::Zero();
}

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
//
// The reference form: one neighbour at a time.
template <class GradientKernel, class Boundary = OpenSpace>
void compute_velocity_gradient_scalar(Particles& p, const tree::NeighbourLists& neighbours,
                                      const ActiveSet* active = nullptr,
                                      const Boundary& boundary = {}) {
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
    p.velocity_gradient[i] = corrected_gradient(d, c);
  }
}

// The same sums eight neighbours at a time (sim/core/simd.hpp's lanes), each batch gathering
// the neighbours' x, v, m and rho straight from the particle arrays: D in nine lane-wise sums,
// the symmetric C in six. The results differ from the scalar loop's by summation round-off
// only (bounds in test_reconstruction).
template <class GradientKernel, class Boundary = OpenSpace>
void compute_velocity_gradient(Particles& p, const tree::NeighbourLists& neighbours,
                               const ActiveSet* active = nullptr, const Boundary& boundary = {}) {
  using D = simd::Double8;
  using Index = simd::Index8;
  using Gradient = kernels::Lanes<GradientKernel>;
  if (p.velocity_gradient.size() != p.size()) p.velocity_gradient.resize(p.size(), Mat3::Zero());
  const double* const position = p.position.data()->data();
  const double* const velocity = p.velocity.data()->data();
  const double* const mass = p.mass.data();
  const double* const rho = p.density.data();
  const auto n = static_cast<std::ptrdiff_t>(loop_count(active, p.size()));
#pragma omp parallel for schedule(dynamic, 256) if (n > heavy_parallel_threshold)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    const std::size_t i = particle_at(active, k);
    const D h_i = D::broadcast(p.smoothing_length[i]);
    D x_i[3], v_i[3];
    for (int a = 0; a < 3; ++a) {
      x_i[a] = D::broadcast(position[3 * i + a]);
      v_i[a] = D::broadcast(velocity[3 * i + a]);
    }
    D d[9], c[6];  // d[3 a + b]; c: xx, xy, xz, yy, yz, zz
    for (D& sum : d) sum = D::zero();
    for (D& sum : c) sum = D::zero();
    const auto list = neighbours.of(i);
    for (std::size_t b = 0; b < list.size(); b += 8) {
      const simd::Mask valid = simd::first_lanes(list.size() - b);
      const Index j = Index::load(valid, list.data() + b);
      const Index j3 = times(j, 3);
      D x[3], v[3];
      for (int a = 0; a < 3; ++a) {
        x[a] = boundary.component(x_i[a] - D::gather(valid, position + a, j3), a);
        v[a] = v_i[a] - D::gather(valid, velocity + a, j3);
      }
      const D r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
      // Unused lanes hold 0/0 from their zero mass and density: masked out of every sum.
      const D weight =
          zero_unless(valid, D::broadcast(-1.0) * D::gather(valid, mass, j) /
                                 D::gather(valid, rho, j) * Gradient::gradient_factor(r2, h_i));
      D wx[3];
      for (int a = 0; a < 3; ++a) wx[a] = weight * x[a];
      for (int a = 0; a < 3; ++a)
        for (int e = 0; e < 3; ++e) d[3 * a + e] = d[3 * a + e] + v[a] * wx[e];
      c[0] = c[0] + x[0] * wx[0], c[1] = c[1] + x[0] * wx[1], c[2] = c[2] + x[0] * wx[2];
      c[3] = c[3] + x[1] * wx[1], c[4] = c[4] + x[1] * wx[2], c[5] = c[5] + x[2] * wx[2];
    }
    Mat3 sum_d, sum_c;
    for (int a = 0; a < 3; ++a)
      for (int e = 0; e < 3; ++e) sum_d(a, e) = reduce_add(d[3 * a + e]);
    sum_c << reduce_add(c[0]), reduce_add(c[1]), reduce_add(c[2]),  //
        0, reduce_add(c[3]), reduce_add(c[4]),                      //
        0, 0, reduce_add(c[5]);
    sum_c(1, 0) = sum_c(0, 1), sum_c(2, 0) = sum_c(0, 2), sum_c(2, 1) = sum_c(1, 2);
    p.velocity_gradient[i] = corrected_gradient(sum_d, sum_c);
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
