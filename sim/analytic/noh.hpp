#pragma once

// Noh's (1987) implosion: cold gas of density rho_0 streaming radially inward at speed v_0
// onto the origin. A shock leaves the centre at speed (gamma - 1) v_0 / 2; behind it the gas is
// at rest with density rho_0 ((gamma + 1) / (gamma - 1))^3 in three dimensions (64 rho_0 for
// gamma = 5/3) and specific internal energy v_0^2 / 2; ahead of it the converging flow has
// compressed to rho_0 (1 + v_0 t / r)^2. SPH's viscosity heats the gas at the centre beyond
// this ("wall heating"), which the validation reports rather than hides.
namespace sphlab::analytic {

struct NohState {
  double density = 0, velocity = 0, pressure = 0;  // velocity radial, negative inward
};

struct Noh {
  double gamma = 5.0 / 3.0;
  double density = 1;  // rho_0
  double speed = 1;    // v_0 > 0, inward

  double shock_radius(double time) const { return 0.5 * (gamma - 1) * speed * time; }
  double post_shock_density() const {
    const double compression = (gamma + 1) / (gamma - 1);
    return density * compression * compression * compression;
  }
  NohState state(double r, double time) const;
};

}  // namespace sphlab::analytic
