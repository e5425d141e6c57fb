#pragma once

#include <vector>

#include "sim/core/active_set.hpp"
#include "sim/core/particles.hpp"
#include "sim/timestep/time_bins.hpp"

namespace sphlab::integrators {

using timestep::Tick;

// Kick-drift-kick leapfrog on the time-line of a block cycle (thesis §7.2.4 and Figure 15;
// Saitoh & Makino 2009). A particle's step runs from tick b = step_begin to e = step_end, tau
// seconds per tick, S = (e - b) tau. Between its kicks it carries
//   x:      drifted to now with the half-kicked velocity v(b) + a(b) S / 2 (exactly KDK's drift),
//   v, u:   predicted to now, v(b) + a(b) (t - b tau) and u(b) + du/dt(b) (t - b tau), which is
//           what its neighbours' SPH sums and viscosity see,
//   rho:    predicted by the continuity equation, rho <- rho exp(-div v dt);
// h, the acceleration and the rates stay those of its last force evaluation. When the step ends,
// the forces at the new positions close it:
//   v(e) = v_pred(e) + (a(e) - a(b)) S / 2 = v(b) + (a(b) + a(e)) S / 2,
// KDK's two half kicks, and u likewise. With one bin this is the global KDK leapfrog. The
// acceleration of the step's start is kept in previous_acceleration (and the rate in
// previous_internal_energy_rate) while the new forces are evaluated.

// Moves every particle from tick `from` to tick `to`.
void drift(Particles& gas, Tick from, Tick to, double tick_seconds);

// The closing kicks of the active particles, whose steps end at `now`.
void close_kicks(Particles& gas, const ActiveSet& active, Tick now, double tick_seconds);

// Cuts particle j's step, at tick `now`, to end at `new_end` (a woken particle): its drift so far
// used the longer step's half kick, so it is moved to where the shorter step's would have put it,
// x += a(b) (S' - S) / 2 (now - b) tau; the step is then exactly KDK with the new length S'.
void shorten_step(Particles& gas, std::size_t j, Tick new_end, Tick now, double tick_seconds);

// Point masses are active at every sub-step: each takes the step dt from now.
void drift_points(std::vector<PointMass>& points, double dt);
void close_point_kicks(std::vector<PointMass>& points, double dt);

}  // namespace sphlab::integrators
