#include "sim/core/parallel.hpp"
#include "sim/eos/eos.hpp"

namespace sphlab::eos {

void evaluate(const EquationOfState& eos, std::span<const double> density,
              std::span<const double> internal_energy, std::span<double> pressure,
              std::span<double> sound_speed) {
  std::visit(
      [&](const auto& law) {
        const auto n = static_cast<std::ptrdiff_t>(density.size());
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
        for (std::ptrdiff_t i = 0; i < n; ++i) {
          const auto state = law(density[i], internal_energy[i]);
          pressure[i] = state.pressure;
          sound_speed[i] = state.sound_speed;
        }
      },
      eos);
}

void evaluate(const EquationOfState& eos, std::span<const double> density,
              std::span<const double> internal_energy, std::span<double> pressure,
              std::span<double> sound_speed, std::span<const std::uint32_t> indices) {
  std::visit(
      [&](const auto& law) {
        const auto n = static_cast<std::ptrdiff_t>(indices.size());
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
        for (std::ptrdiff_t k = 0; k < n; ++k) {
          const std::uint32_t i = indices[k];
          const auto state = law(density[i], internal_energy[i]);
          pressure[i] = state.pressure;
          sound_speed[i] = state.sound_speed;
        }
      },
      eos);
}

double initial_internal_energy(const EquationOfState& eos, double density, double fallback) {
  return std::visit(
      [&](const auto& law) -> double {
        if constexpr (requires { law.internal_energy(density); })
          return law.internal_energy(density);
        else
          return fallback;
      },
      eos);
}

bool depends_on_internal_energy(const EquationOfState& eos) {
  return std::holds_alternative<IdealGas>(eos) || std::holds_alternative<WadaKokubo>(eos);
}

}  // namespace sphlab::eos
