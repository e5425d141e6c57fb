#pragma once

#include "sim/core/active_set.hpp"
#include "sim/core/parallel.hpp"
#include "sim/core/particles.hpp"
#include "sim/kernels/kernel_choice.hpp"
#include "sim/tree/neighbours.hpp"

namespace sphlab::hydro {

// Density by summation, thesis eq. (7) with f = rho, the poly6 kernel (eq. 22) and the
// symmetric smoothing length h_ij = max(h_i, h_j) (eq. 51), the particle itself included:
//   rho_i = m_i W(0, h_i) + sum_j m_j W(r_ij, h_ij).
// Also counts N_i, the neighbours inside the particle's own h_i, for eq. (49). For the active
// particles only if `active` is given.
template <class Kernel = kernels::Poly6>
void compute_density(Particles& p, const tree::NeighbourLists& neighbours,
                     const ActiveSet* active = nullptr) {
  const auto n = static_cast<std::ptrdiff_t>(loop_count(active, p.size()));
#pragma omp parallel for schedule(dynamic, 256) if (n > heavy_parallel_threshold)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    const std::size_t i = particle_at(active, k);
    const Vec3 xi = p.position[i];
    const double hi = p.smoothing_length[i];
    double rho = p.mass[i] * Kernel::value(0.0, hi);
    std::uint32_t inside_own_h = 0;
    for (const std::uint32_t j : neighbours.of(i)) {
      const double r2 = (p.position[j] - xi).squaredNorm();
      rho += p.mass[j] * Kernel::value(r2, std::max(hi, p.smoothing_length[j]));
      inside_own_h += r2 <= hi * hi;
    }
    p.density[i] = rho;
    p.neighbour_count[i] = inside_own_h;
  }
}

// The same with the kernel chosen at run time (PhysicsConfig's hydro.kernels.density).
inline void compute_density(kernels::KernelName kernel, Particles& p,
                            const tree::NeighbourLists& neighbours,
                            const ActiveSet* active = nullptr) {
  kernels::with_kernel(
      kernel, [&]<class Kernel>(Kernel) { compute_density<Kernel>(p, neighbours, active); });
}

}  // namespace sphlab::hydro
