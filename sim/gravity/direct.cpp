#include "sim/core/parallel.hpp"
#include "sim/gravity/direct.hpp"

#include <vector>

#include "sim/gravity/softening.hpp"

namespace sphlab::gravity {

void direct_gravity(std::span<const Vec3> position, std::span<const double> mass, double softening,
                    double G, std::span<Vec3> acceleration, std::span<double> potential,
                    const ActiveSet* targets) {
  const auto n = static_cast<std::ptrdiff_t>(position.size());
  const auto target_count = static_cast<std::ptrdiff_t>(loop_count(targets, position.size()));
  // Sources as separate coordinate arrays so that the inner loop vectorises.
  std::vector<double> xs(n), ys(n), zs(n);
  for (std::ptrdiff_t j = 0; j < n; ++j) {
    xs[j] = position[j].x();
    ys[j] = position[j].y();
    zs[j] = position[j].z();
  }
  const double eps2 = softening * softening;
#pragma omp parallel for schedule(dynamic, 64) if (target_count > heavy_parallel_threshold)
  for (std::ptrdiff_t k = 0; k < target_count; ++k) {
    const auto i = static_cast<std::ptrdiff_t>(particle_at(targets, k));
    const double xi = xs[i], yi = ys[i], zi = zs[i];
    double ax = 0, ay = 0, az = 0, phi = 0;
#pragma omp simd reduction(+ : ax, ay, az, phi)
    for (std::ptrdiff_t j = 0; j < n; ++j) {
      const double dx = xs[j] - xi, dy = ys[j] - yi, dz = zs[j] - zi;
      const double r2 = dx * dx + dy * dy + dz * dz;
      // A particle does not attract itself; the +1 keeps its (unused) term finite when eps = 0.
      const double other = (j == i) ? 0.0 : 1.0;
      const PlummerPair k = plummer(r2 + (1.0 - other), eps2);
      const double m = other * mass[j];
      ax += m * k.inverse_cube * dx;
      ay += m * k.inverse_cube * dy;
      az += m * k.inverse_cube * dz;
      phi -= m * k.inverse_distance;
    }
    acceleration[i] += G * Vec3(ax, ay, az);
    potential[i] = G * phi;
  }
}

}  // namespace sphlab::gravity
