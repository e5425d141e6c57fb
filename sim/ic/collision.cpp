#include "sim/ic/collision.hpp"

#include <cmath>
#include <stdexcept>

namespace sphlab::ic {

CollisionSetup collision_course(double target_mass, double target_radius, double impactor_mass,
                                double impactor_radius, double impact_speed, double impact_angle,
                                double start_distance, double G) {
  const double contact = target_radius + impactor_radius;
  if (!(start_distance >= contact))
    throw std::invalid_argument("the start separation must be at least the sum of the radii");
  const double mu = G * (target_mass + impactor_mass);
  // Relative state at contact: impactor minus target. The impactor sits at +x; its velocity
  // points inwards, making `impact_angle` with -x.
  Vec3 r(contact, 0, 0);
  Vec3 v(-impact_speed * std::cos(impact_angle), -impact_speed * std::sin(impact_angle), 0);
  // A speed at contact below the mutual escape speed means a bound orbit: the bodies can only
  // have started inside its apocentre, so the start moves in to 98% of it.
  const double energy = 0.5 * v.squaredNorm() - mu / contact;
  if (energy < 0) {
    const double a = -mu / (2 * energy);
    const double h = r.cross(v).norm();
    const double e = std::sqrt(std::max(0.0, 1 + 2 * energy * h * h / (mu * mu)));
    start_distance = std::min(start_distance, std::max(contact, 0.98 * a * (1 + e)));
  }
  // Backwards in time: leapfrog with a negative step until the separation is reached.
  const double dt = -1e-4 * std::sqrt(contact * contact * contact / mu);
  double elapsed = 0;
  auto acceleration = [mu](const Vec3& x) { return Vec3(-mu * x / std::pow(x.norm(), 3)); };
  Vec3 a = acceleration(r);
  while (r.norm() < start_distance) {
    const Vec3 half = v + 0.5 * dt * a;
    r += dt * half;
    a = acceleration(r);
    v = half + 0.5 * dt * a;
    elapsed -= dt;
  }
  // Into the centre-of-mass frame.
  const double total = target_mass + impactor_mass;
  CollisionSetup s;
  s.target_position = -impactor_mass / total * r;
  s.impactor_position = target_mass / total * r;
  s.target_velocity = -impactor_mass / total * v;
  s.impactor_velocity = target_mass / total * v;
  s.time_to_contact = elapsed;
  s.start_distance = r.norm();
  return s;
}

}  // namespace sphlab::ic
