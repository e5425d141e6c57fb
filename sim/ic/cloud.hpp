#pragma once

#include <cstdint>

#include "sim/core/particles.hpp"

namespace sphlab::ic {

// Adds a random solenoidal (divergence-free) velocity field to a body: a sum of 64 plane waves
// v = sum_m A_m (e_m x k_m/|k_m|) sin(k_m . x + phi_m) with wavelengths from the body's diameter
// down to a tenth of it and amplitudes A ~ k^-2 (a k^-4 power spectrum, as observed in molecular
// clouds: Larson 1981), scaled so the mass-weighted rms speed is `rms_speed`. The mean momentum
// is removed afterwards, so the body's centre of mass does not drift.
void add_turbulence(Particles& body, double rms_speed, double radius, std::uint64_t seed);

// Adds solid-body rotation about the z axis through the body's centre of mass: v += omega x r.
void add_rotation(Particles& body, double angular_speed);

// The angular speed that gives a uniform sphere a ratio beta = E_rot / |E_grav| of rotational
// to gravitational energy: E_rot = I omega^2 / 2 with I = (2/5) M R^2, |E_grav| = (3/5) G M^2 / R,
// so omega = sqrt(3 beta G M / R^3).
double rotation_for_energy_ratio(double beta, double mass, double radius, double G);

}  // namespace sphlab::ic
