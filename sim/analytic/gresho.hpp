#pragma once

// The Gresho–Chan (1990) vortex: a stationary rotating flow of uniform density 1 in which the
// pressure gradient balances the centripetal acceleration exactly, dP/dr = v_phi^2 / r, with
//   v_phi = 5r (r < 0.2), 2 - 5r (0.2 <= r < 0.4), 0 beyond;
//   P = 5 + 12.5 r^2 (r < 0.2), 9 + 12.5 r^2 - 20 r + 4 ln(5r) (0.2 <= r < 0.4),
//       3 + 4 ln 2 beyond.
// Any drift of v_phi from this is the scheme's error (for SPH, its E0 error: Read et al. 2010).
namespace sphlab::analytic {

double gresho_velocity(double r);
double gresho_pressure(double r);

}  // namespace sphlab::analytic
