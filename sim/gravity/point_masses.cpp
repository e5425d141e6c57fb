#include "sim/core/parallel.hpp"
#include "sim/gravity/point_masses.hpp"

#include <algorithm>

#include "sim/gravity/softening.hpp"

namespace sphlab::gravity {

double point_mass_gravity(Particles& gas, std::vector<PointMass>& points, double gas_softening,
                          double G, const ActiveSet* active) {
  const auto n = static_cast<std::ptrdiff_t>(gas.size());
  for (auto& point : points) {
    const double eps = std::max(gas_softening, point.softening);
    const double eps2 = eps * eps;
    const Vec3 xp = point.position;
    const double mp = point.mass;
    // The gas's pull on the point, per unit point mass, summed in an order the thread count
    // fixes (an OpenMP reduction would make runs on three or more threads differ).
    const Vec3 pull = ordered_sum(
        n, Vec3::Zero().eval(),
        [&](std::ptrdiff_t i) -> Vec3 {
          const Vec3 d = xp - gas.position[i];
          const PlummerPair k = plummer(d.squaredNorm(), eps2);
          if (!active || active->contains(i)) {
            gas.acceleration[i] += G * mp * k.inverse_cube * d;
            gas.potential[i] -= G * mp * k.inverse_distance;
          }
          return -G * gas.mass[i] * k.inverse_cube * d;
        },
        n > parallel_threshold);
    if (!point.fixed) point.acceleration += pull;
  }
  double pair_energy = 0;
  for (std::size_t a = 0; a < points.size(); ++a)
    for (std::size_t b = a + 1; b < points.size(); ++b) {
      PointMass& pa = points[a];
      PointMass& pb = points[b];
      const double eps = std::max(pa.softening, pb.softening);
      const Vec3 d = pb.position - pa.position;
      const PlummerPair k = plummer(d.squaredNorm(), eps * eps);
      if (!pa.fixed) pa.acceleration += G * pb.mass * k.inverse_cube * d;
      if (!pb.fixed) pb.acceleration -= G * pa.mass * k.inverse_cube * d;
      if (!(pa.fixed && pb.fixed)) pair_energy -= G * pa.mass * pb.mass * k.inverse_distance;
    }
  return pair_energy;
}

}  // namespace sphlab::gravity
