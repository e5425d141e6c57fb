#pragma once

#include <limits>
#include <vector>

namespace sphlab::analytic {

// The Lane-Emden equation for a polytrope of index n (Chandrasekhar 1939, ch. IV):
//   (1/xi^2) d/dxi (xi^2 dtheta/dxi) = -theta^n,  theta(0) = 1, theta'(0) = 0,
// with rho = rho_c theta^n, r = a xi, a^2 = (n+1) K rho_c^(1/n - 1) / (4 pi G).
// Solved by GSL's adaptive Runge-Kutta-Prince-Dormand (8,9) integrator to the first zero xi_1.
class LaneEmden {
 public:
  // n in [0, 5): integrates to the surface. A finite xi_max stops there instead if the surface
  // lies further out, which any n >= 0 allows (n >= 5 has no surface): the solution is then
  // tabulated on [0, xi_max] and has no first zero.
  explicit LaneEmden(double n, double xi_max = std::numeric_limits<double>::infinity());

  double index() const { return n_; }
  bool has_surface() const { return has_surface_; }
  // The accessors below need the surface and throw std::logic_error without one.
  double first_zero() const;     // xi_1
  double surface_slope() const;  // theta'(xi_1)
  // omega_n = -xi_1^2 theta'(xi_1): M = 4 pi a^3 rho_c omega_n.
  double mass_constant() const { return -first_zero() * first_zero() * surface_slope(); }
  // rho_c / rho_mean = xi_1^3 / (3 omega_n) (Chandrasekhar 1939, ch. IV).
  double central_to_mean_density() const {
    return first_zero() * first_zero() * first_zero() / (3 * mass_constant());
  }

  // theta and theta' for xi >= 0; beyond the surface theta = 0 and theta' = theta'(xi_1). Past
  // xi_max of a solution without a surface they throw std::domain_error.
  double theta(double xi) const;
  double dtheta(double xi) const;
  // Mass inside xi as a fraction of the total: xi^2 theta'(xi) / (xi_1^2 theta'(xi_1)).
  double mass_fraction(double xi) const;

 private:
  struct Sample {
    double theta, dtheta;
  };
  Sample interpolate(double xi) const;
  void require_surface() const;
  double second_derivative(double xi, double theta, double dtheta) const;

  double n_;
  bool has_surface_ = false;
  double xi1_ = 0;
  double dtheta_xi1_ = 0;
  std::vector<double> xi_, theta_, dtheta_;  // a fine table, read by cubic Hermite interpolation
};

// theta_1(xi) = sin(xi)/xi and theta_5(xi) = (1 + xi^2/3)^(-1/2): closed forms for n = 1 and 5.
double lane_emden_n1(double xi);
double lane_emden_n5(double xi);

// A polytropic star P = K rho^(1 + 1/n) of mass M, any consistent units (SI in sphlab).
struct Polytrope {
  double n, K, mass, radius, central_density;
};
// K and central density from the radius (0 < n < 5).
Polytrope polytrope_from_radius(double n, double mass, double radius, double G);
// Radius and central density from K (0 < n < 5, n != 3: for n = 3 the mass fixes K instead).
Polytrope polytrope_from_K(double n, double mass, double K, double G);

// The structure of a polytrope: rho(r), P(r), M(r) from its Lane-Emden solution.
class PolytropeProfile {
 public:
  explicit PolytropeProfile(const Polytrope& star);

  const Polytrope& star() const { return star_; }
  const LaneEmden& solution() const { return solution_; }
  double scale_length() const { return star_.radius / solution_.first_zero(); }  // a
  double mean_density() const;

  // Zero outside the radius; the total mass there.
  double density(double r) const;        // rho_c theta(r/a)^n
  double pressure(double r) const;       // K rho^(1 + 1/n)
  double enclosed_mass(double r) const;  // M(r) = -4 pi a^3 rho_c xi^2 theta'(xi)

 private:
  Polytrope star_;
  LaneEmden solution_;
};

}  // namespace sphlab::analytic
