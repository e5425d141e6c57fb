#include "sim/core/parallel.hpp"
#include "sim/integrators/beeman.hpp"

namespace sphlab::integrators {

void beeman_predict(Particles& gas, std::vector<PointMass>& points, double dt,
                    double dt_previous) {
  const double r = dt_previous > 0 ? dt / dt_previous : 0.0;
  // The last corrector's weights assumed this step equals the previous one.
  const double fix = dt_previous > 0 ? (dt_previous * dt_previous - dt * dt) / (6.0 * dt_previous) : 0.0;
  const double dt2_6 = dt * dt / 6.0;
  const auto n = static_cast<std::ptrdiff_t>(gas.size());
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Vec3 a = gas.acceleration[i];
    const Vec3 a_old = gas.previous_acceleration[i];
    gas.velocity[i] += fix * (a - a_old);
    gas.internal_energy[i] += fix * (gas.internal_energy_rate[i] - gas.previous_internal_energy_rate[i]);
    gas.position[i] += gas.velocity[i] * dt + dt2_6 * ((3.0 + r) * a - r * a_old);
    gas.velocity[i] += dt * ((1.0 + 0.5 * r) * a - 0.5 * r * a_old);
    gas.velocity_correction[i] = r * a_old - (1.0 + r) * a;
    gas.previous_acceleration[i] = a;

    const double du = gas.internal_energy_rate[i];
    const double du_old = gas.previous_internal_energy_rate[i];
    gas.internal_energy[i] += dt * ((1.0 + 0.5 * r) * du - 0.5 * r * du_old);
    gas.energy_correction[i] = r * du_old - (1.0 + r) * du;
    gas.previous_internal_energy_rate[i] = du;
  }
  for (auto& point : points) {
    if (point.fixed) continue;
    const Vec3 a = point.acceleration;
    const Vec3 a_old = point.previous_acceleration;
    point.velocity += fix * (a - a_old);
    point.position += point.velocity * dt + dt2_6 * ((3.0 + r) * a - r * a_old);
    point.velocity += dt * ((1.0 + 0.5 * r) * a - 0.5 * r * a_old);
    point.velocity_correction = r * a_old - (1.0 + r) * a;
    point.previous_acceleration = a;
  }
}

void beeman_correct(Particles& gas, std::vector<PointMass>& points, double dt) {
  const double dt_3 = dt / 3.0;
  const auto n = static_cast<std::ptrdiff_t>(gas.size());
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    gas.velocity[i] += dt_3 * (gas.acceleration[i] + gas.velocity_correction[i]);
    gas.internal_energy[i] += dt_3 * (gas.internal_energy_rate[i] + gas.energy_correction[i]);
  }
  for (auto& point : points)
    if (!point.fixed) point.velocity += dt_3 * (point.acceleration + point.velocity_correction);
}

}  // namespace sphlab::integrators
