#include "sim/integrators/leapfrog.hpp"

#include <cmath>

#include "sim/core/parallel.hpp"

namespace sphlab::integrators {

void drift(Particles& gas, Tick from, Tick to, double tick_seconds) {
  const double dt = static_cast<double>(to - from) * tick_seconds;
  const auto n = static_cast<std::ptrdiff_t>(gas.size());
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Vec3 a = gas.acceleration[i];
    // v(b) + a S/2, from the velocity predicted to `from`.
    const double half_step = 0.5 * static_cast<double>(gas.step_end[i] - gas.step_begin[i]);
    const double elapsed = static_cast<double>(from - gas.step_begin[i]);
    gas.position[i] += (gas.velocity[i] + (half_step - elapsed) * tick_seconds * a) * dt;
    gas.velocity[i] += dt * a;
    gas.internal_energy[i] += dt * gas.internal_energy_rate[i];
    gas.density[i] *= std::exp(-gas.velocity_divergence[i] * dt);
  }
}

void close_kicks(Particles& gas, const ActiveSet& active, Tick now, double tick_seconds) {
  const auto indices = active.indices();
  const auto count = static_cast<std::ptrdiff_t>(indices.size());
#pragma omp parallel for schedule(static) if (count > parallel_threshold)
  for (std::ptrdiff_t k = 0; k < count; ++k) {
    const std::uint32_t i = indices[k];
    const double half_step = 0.5 * static_cast<double>(now - gas.step_begin[i]) * tick_seconds;
    gas.velocity[i] += half_step * (gas.acceleration[i] - gas.previous_acceleration[i]);
    gas.internal_energy[i] +=
        half_step * (gas.internal_energy_rate[i] - gas.previous_internal_energy_rate[i]);
  }
}

void shorten_step(Particles& gas, std::size_t j, Tick new_end, Tick now, double tick_seconds) {
  const double shortening = static_cast<double>(new_end - gas.step_end[j]) * tick_seconds;
  const double elapsed = static_cast<double>(now - gas.step_begin[j]) * tick_seconds;
  gas.position[j] += 0.5 * shortening * elapsed * gas.acceleration[j];
  gas.step_end[j] = new_end;
}

void drift_points(std::vector<PointMass>& points, double dt) {
  for (auto& point : points) {
    if (point.fixed) continue;
    point.position += (point.velocity + 0.5 * dt * point.acceleration) * dt;
    point.velocity += dt * point.acceleration;
  }
}

void close_point_kicks(std::vector<PointMass>& points, double dt) {
  for (auto& point : points)
    if (!point.fixed)
      point.velocity += 0.5 * dt * (point.acceleration - point.previous_acceleration);
}

}  // namespace sphlab::integrators
