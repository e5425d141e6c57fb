#pragma once

// The Sedov–Taylor blast wave: energy E released at a point in a cold uniform gas of density
// rho_0 and ratio of specific heats gamma drives a spherical shock at
//   R(t) = xi_0 (E t^2 / rho_0)^(1/5),
// behind which the flow is self-similar in r / R. Sedov's closed-form solution as Landau &
// Lifshitz (Fluid Mechanics, §106) give it: with v = (2r / 5t) V, rho = rho_0 G and
// c^2 = (4 r^2 / 25 t^2) Z, V runs from 2 / (gamma + 1) at the shock to 1 / gamma at the
// centre, and
//   (r/R)^5 = [(g+1)V/2]^-2 [(g+1)/(7-g) (5 - (3g-1)V)]^nu1 [(g+1)/(g-1) (gV - 1)]^nu2,
//   G = (g+1)/(g-1) [(g+1)/(g-1) (gV - 1)]^nu3 [(g+1)/(7-g) (5 - (3g-1)V)]^nu4
//       [(g+1)/(g-1) (1 - V)]^nu5,
//   Z = g (g-1) (1 - V) V^2 / (2 (gV - 1)),
// nu1 = -(13g^2 - 7g + 12) / ((3g-1)(2g+1)), nu2 = 5(g-1)/(2g+1), nu3 = 3/(2g+1),
// nu4 = -nu1/(2-g), nu5 = -2/(2-g). xi_0 follows from the energy inside the shock being E.
namespace sphlab::analytic {

class SedovTaylor {
 public:
  // gamma in (1, 2): the closed form's exponents (nu4, nu5) need gamma < 2. Throws
  // std::invalid_argument otherwise.
  explicit SedovTaylor(double gamma);

  double gamma() const { return gamma_; }
  // xi_0, from E = (16 pi / 25) xi_0^5 E int_0^1 G (V^2/2 + Z/(g(g-1))) x^4 dx.
  double xi0() const { return xi0_; }
  double shock_radius(double energy, double density, double time) const;

  // The flow at radius r and time t > 0 (SI or any consistent units); outside the shock the
  // undisturbed cold gas (rho_0, at rest, zero pressure).
  struct State {
    double density = 0, velocity = 0, pressure = 0;
  };
  State state(double r, double time, double energy, double density) const;

 private:
  // The profile is parametrised by w = gV - 1, from 0 at the centre to (g-1)/(g+1) at the
  // shock, rather than by V: near the centre r/R ~ w^(nu2/5) with nu2/5 about 0.1, so the inner
  // tenth of the radius lies within 1e-10 of V = 1/g, below what V itself resolves.
  double radius_fraction(double w) const;  // r / R
  double compression(double w) const;      // G
  double sound_speed_factor(double w) const;  // Z
  double w_at(double radius_fraction) const;

  double gamma_;
  double nu1_, nu2_, nu3_, nu4_, nu5_;
  double xi0_ = 0;
};

}  // namespace sphlab::analytic
