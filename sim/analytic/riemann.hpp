#pragma once

// The exact solution of the Riemann problem for an ideal gas P = (gamma - 1) rho u in one
// dimension (Toro 2009, "Riemann Solvers and Numerical Methods for Fluid Dynamics", ch. 4): two
// uniform states meeting at x = 0 at t = 0 evolve into a left wave (shock or rarefaction), a
// contact discontinuity and a right wave, self-similar in x / t. The reference of the Sod shock
// tube (Sod 1978: left 1, 0, 1; right 0.125, 0, 0.1; gamma = 1.4, or 5/3 as SPH codes run it).
namespace sphlab::analytic {

struct GasState {
  double density = 0;
  double velocity = 0;
  double pressure = 0;
};

class RiemannSolution {
 public:
  // Throws std::invalid_argument for a non-positive density or pressure or gamma <= 1, and
  // std::domain_error when the states fly apart fast enough to open a vacuum between them
  // (Toro's pressure positivity condition, eq. 4.40), which this solver does not treat.
  RiemannSolution(GasState left, GasState right, double gamma);

  // The star region between the waves (Toro eq. 4.9, 4.53–4.57): its pressure and velocity,
  // and the density on each side of the contact.
  double star_pressure() const { return p_star_; }
  double star_velocity() const { return u_star_; }
  double star_density_left() const;
  double star_density_right() const;

  // The state at x / t = s (Toro §4.5's sampling).
  GasState sample(double s) const;

 private:
  struct Side {
    GasState state;
    double sound_speed;
  };
  // f_K(p) and its derivative (Toro eq. 4.6, 4.7, 4.37): the velocity change across wave K.
  double wave_function(const Side& k, double p, double* derivative) const;
  GasState sample_side(const Side& k, double s, double sign) const;

  Side left_, right_;
  double gamma_;
  double p_star_ = 0, u_star_ = 0;
};

}  // namespace sphlab::analytic
