#pragma once

// A time-dependent artificial viscosity: each particle carries its own alpha_i, which rises
// where a shock approaches and decays back to a floor elsewhere, so that the viscosity acts in
// shocks and leaves smooth flows (shear, rotation, sound waves, a smooth collapse) nearly
// inviscid. The pair term takes alpha_ij = (alpha_i + alpha_j) / 2 (forces.hpp). Two switches:
//
// Morris & Monaghan (1997), with the cap (alpha_max - alpha_i) on the source of Rosswog et al.
// (2000, A&A 360, 171):
//   d alpha_i / dt = -(alpha_i - alpha_min) / tau_i + max(-div v_i, 0) (alpha_max - alpha_i).
// Its source is any compression, so a smooth supersonic infall (Evrard's collapse) drives alpha
// to its cap long before any shock forms.
//
// Cullen & Dehnen (2010), in the simplified form of Borrow et al. (2022, MNRAS 511, 2367,
// SPHENIX: d(div v)/dt by the change over the particle's last step, no velocity-gradient
// tensor): the source is the rate at which the compression steepens, over a kernel, against
// the sound speed,
//   A_i = h_i^2 max(-d(div v_i)/dt, 0) where div v_i < 0 (else 0),
//   alpha_loc = alpha_max A_i / (c_i^2 + A_i),
// and alpha_i jumps to alpha_loc when that is higher, else decays towards it on tau_i. A
// steady compression, shear or rotation (where div v is constant or noise) does not feed it; a
// shock arriving makes div v plunge within a few steps.
//
// Both decay on tau_i = h_i / (ell c_i). h_i is the kernel's support radius here (thesis
// eq. 22), twice Morris & Monaghan's h for the cubic spline, so ell = 0.2 is their ell = 0.1 (a
// decay over ~5 support radii' sound-crossing time); div v is the force loop's, thesis eq. (57).
#include <algorithm>
#include <cmath>

#include "sim/core/particles.hpp"

namespace sphlab::hydro {

enum class SwitchKind { none, morris_monaghan, cullen_dehnen };

struct ViscositySwitch {
  SwitchKind kind = SwitchKind::none;  // none: the constant Viscosity::alpha (the thesis)
  double alpha_min = 0.1;              // the floor in smooth flow
  double alpha_max = 1.0;              // the cap in a shock: the thesis's constant alpha
  double decay = 0.2;                  // ell in tau = h / (ell c), h the support radius
  bool on() const { return kind != SwitchKind::none; }
};

// alpha_i over a step dt with div v, c and h held at their values at the step's end. The
// equation is linear in alpha, d alpha/dt = A - B alpha with B = 1/tau + S' and
// A = alpha_min / tau + S' alpha_max (S' = max(-div v, 0)), so it is integrated exactly:
//   alpha <- alpha_eq + (alpha - alpha_eq) exp(-B dt),  alpha_eq = A / B,
// stable for any step, and alpha_eq is a weighted mean of alpha_min and alpha_max, so alpha
// stays between them.
inline double evolved_alpha(double alpha, double dt, double divergence, double sound_speed,
                            double smoothing_length, const ViscositySwitch& s) {
  const double decay_rate = s.decay * sound_speed / smoothing_length;  // 1 / tau
  const double source = std::max(-divergence, 0.0);
  const double rate = decay_rate + source;
  if (!(rate > 0)) return alpha;
  const double equilibrium = (s.alpha_min * decay_rate + s.alpha_max * source) / rate;
  return equilibrium + (alpha - equilibrium) * std::exp(-rate * dt);
}

// Cullen & Dehnen's alpha_i over a step dt, from div v at the step's start and end: alpha_loc
// from the indicator A_i above; above alpha_i it is taken at once (the shock is arriving now),
// below it alpha_i decays towards it exactly, alpha_loc + (alpha - alpha_loc) exp(-dt / tau),
// and never below alpha_min.
inline double evolved_alpha_cullen_dehnen(double alpha, double dt, double divergence_before,
                                          double divergence, double sound_speed,
                                          double smoothing_length, const ViscositySwitch& s) {
  if (!(dt > 0)) return alpha;
  const double steepening = -(divergence - divergence_before) / dt;
  const double indicator = divergence < 0 ? smoothing_length * smoothing_length *
                                                std::max(steepening, 0.0)
                                          : 0.0;
  const double c2 = sound_speed * sound_speed;
  const double local =
      indicator > 0 ? s.alpha_max * indicator / (c2 + indicator) : 0.0;  // c = 0: alpha_max
  const double decay_rate = s.decay * sound_speed / smoothing_length;  // 1 / tau
  const double next =
      local >= alpha ? local : local + (alpha - local) * std::exp(-decay_rate * dt);
  return std::clamp(next, s.alpha_min, s.alpha_max);
}

// Every particle starts at the floor: the source raises alpha within a few steps of a shock
// forming, and a flow in equilibrium starts as it should stay.
inline void start_viscosity_switch(Particles& p, const ViscositySwitch& s) {
  for (double& alpha : p.viscosity_alpha) alpha = s.alpha_min;
}

// Cullen & Dehnen's indicator needs div v at the start of each particle's step: it is kept
// from the forces that closed the step before (or, at the start, from the first forces).
inline void remember_divergence(Particles& p) {
  p.previous_velocity_divergence = p.velocity_divergence;
}

inline void evolve_viscosity_alpha(Particles& p, std::size_t i, double dt,
                                   const ViscositySwitch& s) {
  if (s.kind == SwitchKind::cullen_dehnen) {
    p.viscosity_alpha[i] = evolved_alpha_cullen_dehnen(
        p.viscosity_alpha[i], dt, p.previous_velocity_divergence[i], p.velocity_divergence[i],
        p.sound_speed[i], p.smoothing_length[i], s);
    p.previous_velocity_divergence[i] = p.velocity_divergence[i];
    return;
  }
  p.viscosity_alpha[i] = evolved_alpha(p.viscosity_alpha[i], dt, p.velocity_divergence[i],
                                       p.sound_speed[i], p.smoothing_length[i], s);
}

}  // namespace sphlab::hydro
