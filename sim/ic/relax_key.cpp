#include "sim/ic/relax_key.hpp"

#include <fmt/format.h>

#include <concepts>
#include <cstdint>
#include <optional>
#include <type_traits>
#include <variant>

#include "sim/ic/relax_cache.hpp"

namespace sphlab::ic {

namespace {

// Writes `name=value` fields; numbers exactly, structs field by field.
class KeyWriter {
 public:
  std::string text = "relax-v2";

  void field(const char* name, double value) { append(name, exact(value)); }
  void field(const char* name, bool value) { append(name, value ? "true" : "false"); }
  template <std::integral Integer>
  void field(const char* name, Integer value) { append(name, fmt::format("{}", value)); }
  template <class Enum>
    requires std::is_enum_v<Enum>
  void field(const char* name, Enum value) {
    field(name, static_cast<std::underlying_type_t<Enum>>(value));
  }
  template <class T>
  void field(const char* name, const std::optional<T>& value) {
    if (value)
      field(name, *value);
    else
      append(name, "none");
  }
  template <class... Alternatives>
  void field(const char* name, const std::variant<Alternatives...>& value) {
    append(name, fmt::format("alternative{}", value.index()));
    std::visit([&](const auto& alternative) { write(*this, alternative); }, value);
  }
  // A struct: its own write() below.
  template <class Struct>
    requires std::is_class_v<Struct>
  void field(const char* name, const Struct& value) {
    append(name, "{");
    write(*this, value);
    text += " }";
  }

 private:
  void append(const char* name, const std::string& value) {
    text += ' ';
    text += name;
    text += '=';
    text += value;
  }
};

#define SPHLAB_KEY(member) w.field(#member, member)

void write(KeyWriter& w, const hydro::Viscosity& v) {
  const auto& [alpha, beta, eta2, per_particle_alpha, conductivity, reconstruct_velocity] = v;
  SPHLAB_KEY(alpha), SPHLAB_KEY(beta), SPHLAB_KEY(eta2), SPHLAB_KEY(per_particle_alpha),
      SPHLAB_KEY(conductivity);
  // Named only when on, so that the keys of bodies relaxed before there was a choice still
  // name them.
  if (reconstruct_velocity) SPHLAB_KEY(reconstruct_velocity);
}
void write(KeyWriter& w, const hydro::ViscositySwitch& s) {
  const auto& [kind, alpha_min, alpha_max, decay] = s;
  SPHLAB_KEY(kind), SPHLAB_KEY(alpha_min), SPHLAB_KEY(alpha_max), SPHLAB_KEY(decay);
}
void write(KeyWriter& w, const smoothing::Settings& s) {
  const auto& [target_neighbours, h_min, h_max] = s;
  SPHLAB_KEY(target_neighbours), SPHLAB_KEY(h_min), SPHLAB_KEY(h_max);
}
void write(KeyWriter& w, const kernels::KernelSelection& k) {
  const auto& [density, gradient] = k;
  SPHLAB_KEY(density), SPHLAB_KEY(gradient);
}
void write(KeyWriter& w, const HydroConfig& h) {
  const auto& [enabled, viscosity_enabled, viscosity, smoothing, kernels, formulation,
               viscosity_switch, conductivity] = h;
  SPHLAB_KEY(enabled), SPHLAB_KEY(viscosity_enabled), SPHLAB_KEY(viscosity),
      SPHLAB_KEY(smoothing), SPHLAB_KEY(kernels), SPHLAB_KEY(viscosity_switch),
      SPHLAB_KEY(conductivity);
  // Named only when it is not the thesis's, so that the keys of bodies relaxed before there was
  // a choice still name them.
  if (formulation != hydro::Formulation::thesis) SPHLAB_KEY(formulation);
}
void write(KeyWriter&, const gravity::DirectSettings&) {}
void write(KeyWriter& w, const gravity::BarnesHutSettings& s) {
  const auto& [theta, quadrupole, group_size] = s;
  SPHLAB_KEY(theta), SPHLAB_KEY(quadrupole), SPHLAB_KEY(group_size);
}
void write(KeyWriter& w, const gravity::FmmSettings& s) {
  const auto& [theta, direct_pair_limit] = s;
  SPHLAB_KEY(theta), SPHLAB_KEY(direct_pair_limit);
}
void write(KeyWriter& w, const GravityConfig& g) {
  const auto& [enabled, method, softening, G] = g;
  SPHLAB_KEY(enabled), SPHLAB_KEY(method), SPHLAB_KEY(softening), SPHLAB_KEY(G);
}
void write(KeyWriter& w, const eos::Polytrope& e) {
  const auto& [K, n] = e;
  SPHLAB_KEY(K), SPHLAB_KEY(n);
}
void write(KeyWriter& w, const eos::Isothermal& e) {
  const auto& [sound_speed] = e;
  SPHLAB_KEY(sound_speed);
}
void write(KeyWriter& w, const eos::Barotropic& e) {
  const auto& [sound_speed, critical_density, gamma] = e;
  SPHLAB_KEY(sound_speed), SPHLAB_KEY(critical_density), SPHLAB_KEY(gamma);
}
void write(KeyWriter& w, const eos::IdealGas& e) {
  const auto& [gamma] = e;
  SPHLAB_KEY(gamma);
}
void write(KeyWriter& w, const eos::WadaKokubo& e) {
  const auto& [gamma, C, n] = e;
  SPHLAB_KEY(gamma), SPHLAB_KEY(C), SPHLAB_KEY(n);
}
void write(KeyWriter&, const BeemanIntegrator&) {}
void write(KeyWriter& w, const LeapfrogIntegrator& l) {
  const auto& [block] = l;
  SPHLAB_KEY(block);
}
void write(KeyWriter& w, const timestep::Settings& s) {
  const auto& [courant, velocity_limiter, max_dt, fixed_dt, timestep_limiter] = s;
  SPHLAB_KEY(courant), SPHLAB_KEY(velocity_limiter), SPHLAB_KEY(max_dt), SPHLAB_KEY(fixed_dt),
      SPHLAB_KEY(timestep_limiter);
}
void write(KeyWriter& w, const sinks::SinkSettings& s) {
  const auto& [enabled, density_threshold, accretion_radius, angular_momentum_check, softening] = s;
  SPHLAB_KEY(enabled), SPHLAB_KEY(density_threshold), SPHLAB_KEY(accretion_radius),
      SPHLAB_KEY(angular_momentum_check), SPHLAB_KEY(softening);
}
void write(KeyWriter& w, const Vec3& v) {
  w.field("x", v.x()), w.field("y", v.y()), w.field("z", v.z());
}
void write(KeyWriter& w, const Domain& d) {
  const auto& [periodic, origin, box] = d;
  SPHLAB_KEY(periodic), SPHLAB_KEY(origin), SPHLAB_KEY(box);
}
void write(KeyWriter& w, const PhysicsConfig& p) {
  const auto& [hydro, eos, gravity, integrator, timestep, sinks, domain, leaf_size, damping_time] =
      p;
  SPHLAB_KEY(hydro), SPHLAB_KEY(eos), SPHLAB_KEY(gravity), SPHLAB_KEY(integrator),
      SPHLAB_KEY(timestep), SPHLAB_KEY(sinks), SPHLAB_KEY(domain), SPHLAB_KEY(leaf_size),
      SPHLAB_KEY(damping_time);
}
void write(KeyWriter& w, const SphereSpec& s) {
  const auto& [particles, mass, radius, polytrope_index, power_law_index, target_neighbours, seed,
               body] = s;
  SPHLAB_KEY(particles), SPHLAB_KEY(mass), SPHLAB_KEY(radius), SPHLAB_KEY(polytrope_index),
      SPHLAB_KEY(power_law_index), SPHLAB_KEY(target_neighbours), SPHLAB_KEY(seed),
      SPHLAB_KEY(body);
}
// The profile is a function and cannot be written: relaxation_key refuses such bodies.
void write(KeyWriter& w, const RelaxSettings& r) {
  const auto& [kinetic_ratio, min_dynamical_times, max_dynamical_times, max_steps,
               damping_dynamical_times, internal_energy_profile] = r;
  SPHLAB_KEY(kinetic_ratio), SPHLAB_KEY(min_dynamical_times), SPHLAB_KEY(max_dynamical_times),
      SPHLAB_KEY(max_steps), SPHLAB_KEY(damping_dynamical_times);
}

#undef SPHLAB_KEY

}  // namespace

std::optional<std::string> relaxation_key(const SphereSpec& sphere, const PhysicsConfig& physics,
                                          const RelaxSettings& relax) {
  if (relax.internal_energy_profile) return std::nullopt;
  KeyWriter w;
  w.field("sphere", sphere);
  w.field("physics", physics);
  w.field("relax", relax);
  return w.text;
}

}  // namespace sphlab::ic
