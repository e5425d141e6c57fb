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

std::string integrator_name(const Integrator& integrator) {
  if (const auto* leapfrog = std::get_if<LeapfrogIntegrator>(&integrator))
    return leapfrog->block ? "block-step leapfrog" : "leapfrog";
  return "Beeman";
}

std::string integrator_words(const PhysicsConfig& physics) {
  const std::string name = integrator_name(physics.integrator);
  if (physics.timestep.fixed_dt > 0)
    return fmt::format("{} dt = {:g} s fixed", name, physics.timestep.fixed_dt);
  return fmt::format("{} C = {:g}", name, physics.timestep.courant);
}

}  // namespace

std::string describe_methods(const PhysicsConfig& physics) {
  std::string hydro = "no hydro";
  if (physics.hydro.enabled)
    hydro = fmt::format("{}/{}{}", kernels::kernel_name(physics.hydro.kernels.density),
                        kernels::kernel_name(physics.hydro.kernels.gradient),
                        physics.hydro.viscosity_enabled ? "" : ", no viscosity");
  return fmt::format("{}, {}, {}", gravity_words(physics.gravity), hydro,
                     integrator_words(physics));
}

ConservationRecord conservation_record(std::string case_name, std::string run,
                                       std::string description, const PhysicsConfig& physics,
                                       const DriveOutcome& result) {
  ConservationRecord r;
  r.case_name = std::move(case_name);
  r.run = std::move(run);
  r.description = std::move(description);
  r.methods = describe_methods(physics);
  r.steps = result.steps;
  const ConservationErrors errors = conservation_errors(result.first, result.last);
  r.energy_error = errors.energy;
  r.momentum_error = errors.momentum;
  r.angular_momentum_error = errors.angular_momentum;

  // Energy: Beeman (thesis eq. 60) and kick-drift-kick leapfrog, with global or block steps, are
  // all second order in the step, so the error scales as C^2 for a run whose step the Courant
  // number sets; these runs at C = 0.3 stay near 1e-4 to 1e-3 of the energy scale (a star held
  // for 20 t_dyn: 2e-4), so 5e-3 (C / 0.3)^2 leaves room for the violent runs (collapse, tidal
  // break-up) while a leak of a per cent (a drag, a wrong heating term) fails. A fixed step is
  // the run's own choice and gets the bound of the default C.
  const double courant = physics.timestep.fixed_dt > 0 ? 0.3 : physics.timestep.courant;
  r.energy_bound = 5e-3 * std::pow(courant / 0.3, 2);
  r.energy_reason = fmt::format(
      "{} is second order: the error scales as C^2, 5e-3 (C/0.3)^2 = {:.2g} bounds these "
      "runs (a held star measures 2e-4) while any leak of a per cent fails",
      integrator_name(physics.integrator), r.energy_bound);
  // Momentum: SPH pair forces are equal and opposite (eq. 32), so are direct and fmm gravity
  // (Dehnen 2002: every cell-cell term acts on both cells), point-mass pairs and accretion, and
  // both integrators' updates are linear in the accelerations: what is left is round-off, ~1e-16 per term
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
  // Angular momentum: SPH and direct pair forces are central, so only the integrator's
  // truncation (O(dt^2) for both, not exactly conserving r x v) changes it; fmm's truncated
  // expansions are not exactly central either, a torque of the order of its force error (1e-3
  // at theta 0.34) times a small fraction that does not cancel.
  const bool central = !physics.gravity.enabled ||
                       std::holds_alternative<gravity::DirectSettings>(physics.gravity.method);
  r.angular_momentum_conserved = !physics.domain.periodic;
  r.angular_momentum_bound = central ? 1e-3 : 3e-3;
  r.angular_momentum_reason =
      central ? "central pair forces: only the integrator's O(dt^2) truncation changes L (1e-4 "
                "level at C = 0.3), bound with a margin of 10"
              : "fmm's expansions are not exactly central: torques of the order of its 1e-3 force "
                "error add to the integrator's truncation";
  return r;
}

report::Case conservation_case(const Context& context) {
  report::Case c;
  c.name = "conservation";
  c.description =
      "Total energy (E_kin + E_int + E_pot, plus what accretion removed), linear and angular "
      "momentum at the end of every simulation run of the other cases against their start. "
      "Errors are relative, with scales from the start state: energy to E_s = |E_kin| + "
      "|E_int| + |E_pot|, momentum to sqrt(2 M E_s) (the most momentum mass M can carry with "
      "energy E_s), angular momentum to max(sqrt(2 E_s sum m r^2), |L_0|), its bound likewise. "
      "Bounds follow the methods a run used (direct or fmm gravity: momentum to round-off). "
      "Runs in a periodic box (the hydro tests) have no angular momentum check: the box has no "
      "rotational symmetry, so nothing conserves it.";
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
    if (r.angular_momentum_conserved)
      add("angular_momentum", "relative angular momentum error", r.angular_momentum_error,
          r.angular_momentum_bound, r.angular_momentum_reason);
  }
  return c;
}

}  // namespace sphlab::validation
