#include "validate/cases/stars.hpp"

#include <chrono>
#include <cmath>

#include "sim/ic/relax.hpp"
#include "sim/ic/sphere.hpp"

namespace sphlab::validation {

namespace {

constexpr double ideal_gamma = 5.0 / 3.0;

bool barotropic(double index) { return index < 2; }

}  // namespace

double mean_initial_smoothing(std::size_t particles, double radius, double target_neighbours) {
  return radius * std::cbrt(target_neighbours / static_cast<double>(particles));
}

double case_softening(std::size_t particles, double radius) {
  return 0.1 * mean_initial_smoothing(particles, radius);
}

analytic::Polytrope unit_polytrope(double index) {
  return analytic::polytrope_from_radius(index, 1.0, 1.0, unit_G);
}

PhysicsConfig star_physics(double index, std::size_t particles,
                           const kernels::KernelSelection& kernels, Fault fault) {
  PhysicsConfig physics;
  physics.hydro.kernels = kernels;
  physics.gravity.G = fault == Fault::strong_gravity ? 1.2 * unit_G : unit_G;
  physics.gravity.method = gravity::FmmSettings{};
  physics.gravity.softening = case_softening(particles);
  const double pressure_factor = fault == Fault::weak_pressure ? 0.8 : 1.0;
  if (barotropic(index))
    physics.eos = eos::Polytrope{pressure_factor * unit_polytrope(index).K, index};
  else
    physics.eos = eos::IdealGas{ideal_gamma};
  return physics;
}

RelaxedStar build_relaxed_star(const StarRecipe& recipe, Fault fault) {
  const auto start = std::chrono::steady_clock::now();
  RelaxedStar star;
  star.physics = star_physics(recipe.index, recipe.particles, recipe.kernels, fault);
  ic::SphereSpec spec;
  spec.particles = recipe.particles;
  spec.polytrope_index = recipe.index;
  spec.target_neighbours = star.physics.hydro.smoothing.target_neighbours;
  star.particles = ic::lattice_sphere(spec);

  ic::RelaxSettings settings;
  if (!barotropic(recipe.index)) {
    // u = P / ((gamma - 1) rho) with P = K rho_LE^(1 + 1/n) at the particle's mass coordinate,
    // scaled to its own density adiabatically: u = A(m) rho^(gamma - 1) / (gamma - 1), A = P /
    // rho^gamma the profile's entropy function.
    const analytic::PolytropeProfile profile(unit_polytrope(recipe.index));
    const double pressure_factor = fault == Fault::weak_pressure ? 0.8 : 1.0;
    settings.internal_energy_profile = [profile, pressure_factor](double mass_fraction,
                                                                  double density) {
      double lo = 0, hi = profile.star().radius;  // the radius holding this mass fraction
      for (int it = 0; it < 50; ++it) {
        const double mid = 0.5 * (lo + hi);
        (profile.enclosed_mass(mid) < mass_fraction ? lo : hi) = mid;
      }
      const double rho = std::max(profile.density(0.5 * (lo + hi)),
                                  1e-6 * profile.star().central_density);
      const double entropy = pressure_factor * profile.pressure(0.5 * (lo + hi)) /
                             std::pow(rho, ideal_gamma);
      const double rho_i = std::max(density, 1e-12);
      return std::max(entropy, 0.0) * std::pow(rho_i, ideal_gamma - 1) / (ideal_gamma - 1);
    };
  }
  const ic::RelaxReport report = ic::relax_body(star.particles, star.physics, 1.0, settings);
  star.dynamical_times = report.time / report.dynamical_time;
  star.steps = report.steps;
  star.kinetic_ratio = report.kinetic_ratio;
  star.converged = report.converged;
  star.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return star;
}

Particles uniform_sphere(std::size_t particles, std::uint64_t seed) {
  ic::SphereSpec spec;
  spec.particles = particles;
  spec.seed = seed;
  return ic::lattice_sphere(spec);
}

PhysicsConfig run_physics(const PhysicsConfig& relaxed, Fault fault) {
  PhysicsConfig physics = relaxed;
  physics.damping_time = fault == Fault::drag_left_on ? 1.0 : 0.0;  // one t_dyn
  return physics;
}

const RelaxedStar& Context::relaxed_star(const StarRecipe& recipe) {
  auto& slot = stars_[recipe];
  if (!slot) slot = std::make_unique<RelaxedStar>(build_relaxed_star(recipe, options_.fault));
  return *slot;
}

}  // namespace sphlab::validation
