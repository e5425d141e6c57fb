#include "validate/cases/conservation.hpp"

#include <fmt/format.h>

#include <cmath>

#include "sim/kernels/kernel_choice.hpp"

namespace sphlab::validation {

namespace {

bool pairwise_gravity(const GravityConfig& gravity) {
  return !gravity.enabled || !std::holds_alternative<gravity::BarnesHutSettings>(gravity.method);
}

std::string gravity_words(const GravityConfig& gravity) {
  if (!gravity.enabled) return "no gravity";
  if (const auto* fmm = std::get_if<gravity::FmmSettings>(&gravity.method))
    return fmt::format("fmm (theta {:g})", fmm->theta);
  if (const auto* bh = std::get_if<gravity::BarnesHutSettings>(&gravity.method))
    return fmt::format("barnes-hut (theta {:g})", bh->theta);
  return "direct gravity";
}

}  // namespace

std::string describe_methods(const PhysicsConfig& physics) {
  std::string hydro = "no hydro";
  if (physics.hydro.enabled)
    hydro = fmt::format("{}/{}{}", kernels::kernel_name(physics.hydro.kernels.density),
                        kernels::kernel_name(physics.hydro.kernels.gradient),
                        physics.hydro.viscosity_enabled ? "" : ", no viscosity");
  return fmt::format("{}, {}, Beeman C = {:g}", gravity_words(physics.gravity), hydro,
                     physics.timestep.courant);
}

ConservationRecord conservation_record(std::string case_name, std::string run,
                                       std::string description, const PhysicsConfig& physics,
                                       const RunResult& result, const RunScales& scales) {
  ConservationRecord r;
  r.case_name = std::move(case_name);
  r.run = std::move(run);
  r.description = std::move(description);
  r.methods = describe_methods(physics);
  r.steps = result.steps;
  const Diagnostics& a = result.first;
  const Diagnostics& b = result.last;
  const double energy_scale =
      std::abs(a.kinetic_energy) + std::abs(a.internal_energy) + std::abs(a.potential_energy);
  r.energy_error = std::abs(b.conserved_energy() - a.conserved_energy()) / energy_scale;
  const double momentum_scale = scales.mass * scales.speed;
  r.momentum_error = (b.momentum - a.momentum).norm() / momentum_scale;
  const double angular_scale =
      scales.mass * scales.length * scales.speed + a.angular_momentum.norm();
  r.angular_momentum_error = (b.angular_momentum - a.angular_momentum).norm() / angular_scale;

  // Energy: Beeman's truncation error, second order in the step (thesis eq. 60), so it scales
  // as C^2; these runs at C = 0.3 stay near 1e-4 to 1e-3 of the energy scale (a star held for 20
  // t_dyn: 2e-4), so 5e-3 (C / 0.3)^2 leaves room for the violent runs (collapse, tidal break-up)
  // while a leak of a per cent (a drag, a wrong heating term) fails.
  const double courant = physics.timestep.courant;
  r.energy_bound = 5e-3 * std::pow(courant / 0.3, 2);
  r.energy_reason = fmt::format(
      "Beeman is second order: the error scales as C^2, 5e-3 (C/0.3)^2 = {:.2g} bounds these "
      "runs (a held star measures 2e-4) while any leak of a per cent fails",
      r.energy_bound);
  // Momentum: SPH pair forces are equal and opposite (eq. 32), so are direct and fmm gravity
  // (Dehnen 2002: every cell-cell term acts on both cells), point-mass pairs and accretion, and
  // Beeman's updates are linear in the accelerations: what is left is round-off, ~1e-16 per term
  // summed over steps. Barnes-Hut's one-sided cell forces break it (thesis §10.4, Figure 39).
  if (pairwise_gravity(physics.gravity)) {
    r.momentum_bound = 1e-11;
    r.momentum_reason =
        "pairwise forces cancel exactly (SPH eq. 32, direct and fmm gravity, point masses, "
        "accretion): round-off only, ~1e-16 per term accumulated over <= 1e5 steps";
  } else {
    r.momentum_bound = 1e-2;
    r.momentum_reason = "Barnes-Hut forces are not pairwise (thesis Figure 39): the drift is the "
                        "force error, ~1e-3 per dynamical time at theta 0.5";
  }
  // Angular momentum: SPH and direct pair forces are central, so only Beeman's truncation
  // (O(dt^2), not exactly conserving r x v) changes it; fmm's truncated expansions are not
  // exactly central either, a torque of the order of its force error (1e-3 at theta 0.34)
  // times a small fraction that does not cancel.
  const bool central = !physics.gravity.enabled ||
                       std::holds_alternative<gravity::DirectSettings>(physics.gravity.method);
  r.angular_momentum_bound = central ? 1e-3 : 3e-3;
  r.angular_momentum_reason =
      central ? "central pair forces: only Beeman's O(dt^2) truncation changes L (1e-4 level at "
                "C = 0.3), bound with a margin of 10"
              : "fmm's expansions are not exactly central: torques of the order of its 1e-3 force "
                "error add to Beeman's truncation";
  return r;
}

report::Case conservation_case(const Context& context) {
  report::Case c;
  c.name = "conservation";
  c.description =
      "Total energy (E_kin + E_int + E_pot, plus what accretion removed), linear and angular "
      "momentum at the end of every simulation run of the other cases against their start. "
      "Errors are relative: energy to |E_kin| + |E_int| + |E_pot| at the start, momentum to "
      "M v, angular momentum to M R v + |L_0|, with the run's mass, length and speed scales. "
      "Bounds follow the methods a run used (direct or fmm gravity: momentum to round-off).";
  for (const ConservationRecord& r : context.ledger()) {
    const std::string prefix = r.case_name + "." + r.run;
    auto add = [&](const char* what, const char* metric, double value, double bound,
                   const std::string& reason) {
      report::Check check;
      check.name = prefix + "." + what;
      check.metric =
          fmt::format("{}, {}, {} steps ({})", metric, r.description, r.steps, r.methods);
      check.value = value;
      check.tolerance = bound;
      check.comparison = report::Comparison::at_most;
      check.reason_for_tolerance = reason;
      check.noise = 1.0;  // round-off-level values scatter by factors between runs
      report::judge(check);
      c.checks.push_back(std::move(check));
    };
    add("energy", "relative energy error", r.energy_error, r.energy_bound, r.energy_reason);
    add("momentum", "relative momentum error", r.momentum_error, r.momentum_bound,
        r.momentum_reason);
    add("angular_momentum", "relative angular momentum error", r.angular_momentum_error,
        r.angular_momentum_bound, r.angular_momentum_reason);
  }
  return c;
}

}  // namespace sphlab::validation
