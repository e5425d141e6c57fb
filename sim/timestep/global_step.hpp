#pragma once

#include <limits>

#include "sim/core/particles.hpp"
#include "sim/hydro/forces.hpp"

namespace sphlab::timestep {

struct Settings {
  double courant = 0.3;          // C_0, thesis §7.2.1 ("generally set to 0.3")
  bool velocity_limiter = true;  // eq. (59)
  double max_dt = 0;             // s; 0: no cap (block steps: the longest bin's step)
  double fixed_dt = 0;           // s; > 0: every global step takes exactly this (tests)
  // Block steps: Saitoh & Makino's (2009) limiter, steps within 4x of the neighbours' (time_bins.hpp).
  bool timestep_limiter = true;
};

// The three limits of thesis §7.2, each the minimum over all particles, each scaled by the
// Courant number C_0 (eq. 56 and 59 carry it; eq. 55 and 58 are written without it in the thesis,
// and are scaled the same way here so one number sets the safety margin):
//   CFL      (55): C_0 h_i / (c_i + 0.6 (alpha c_i + beta max_j |mu_ij|))
//   force    (58): C_0 sqrt(min(h_i, eps) / |a_i|)
//   velocity (59): C_0 h_i / |v_i|
// In eq. (58) the length is the smaller of h_i and the gravitational softening eps: an isolated
// particle's h grows to reach its neighbours (eq. 49), and with h alone a lone particle falling
// past a planet would take steps far too long for its orbit; eps is the length on which
// gravity changes.
struct Limits {
  double cfl = std::numeric_limits<double>::infinity();
  double force = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();

  double smallest() const { return std::min({cfl, force, velocity}); }
};

Limits global_limits(const Particles& p, const hydro::Viscosity& viscosity, bool hydro_on,
                     double softening, const Settings& settings);

}  // namespace sphlab::timestep
