// Kernel normalisation and consistency: every kernel of sim/kernels integrates to one, its
// gradient is the derivative of its value, and the SPH sums on a uniform lattice (the density and
// the gradient of a linear field) are exact to a bound set by the lattice spacing.
#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "common/constants.hpp"
#include "sim/analytic/kernel_integrals.hpp"
#include "sim/hydro/density.hpp"
#include "sim/kernels/kernel_choice.hpp"
#include "sim/tree/neighbours.hpp"
#include "sim/tree/octree.hpp"
#include "validate/cases/cases.hpp"
#include "validate/cases/checks.hpp"
#include "validate/cases/drive.hpp"

namespace sphlab::validation {

namespace {

using constants::pi;

// Fault::kernel_normalisation: a kernel whose value and gradient are 1 % too large.
template <class Kernel>
struct Misnormalised {
  static constexpr const char* name = Kernel::name;
  static double value(double r2, double h) { return 1.01 * Kernel::value(r2, h); }
  static double gradient_factor(double r2, double h) {
    return 1.01 * Kernel::gradient_factor(r2, h);
  }
};

// A face-centred cubic lattice of cubic cell 1 (number density 4, Voronoi cells of volume 1/4,
// rhombic dodecahedra) filling the cube |x|, |y|, |z| <= reach, each point of mass 1/4: density 1.
struct Lattice {
  tree::Octree octree;
  Particles particles;
  std::vector<std::size_t> interior;  // points within one cell of the centre
};

Lattice fcc_block(double reach) {
  const Vec3 basis[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  const int cells = static_cast<int>(std::ceil(reach));
  std::vector<Vec3> points;
  for (int i = -cells; i <= cells; ++i)
    for (int j = -cells; j <= cells; ++j)
      for (int k = -cells; k <= cells; ++k)
        for (const Vec3& b : basis) {
          const Vec3 x = Vec3(i, j, k) + b;
          if (x.cwiseAbs().maxCoeff() <= reach) points.push_back(x);
        }
  Lattice lattice;
  const auto order = lattice.octree.build(points, 32);
  lattice.particles.resize(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    lattice.particles.position[k] = points[order[k]];
    lattice.particles.mass[k] = 0.25;
    if (points[order[k]].norm() <= 1.0) lattice.interior.push_back(k);
  }
  return lattice;
}

constexpr double fcc_cell_volume = 0.25;

// The support radius that holds `neighbours` lattice points on average (number density 4).
double support_for(double neighbours) { return std::cbrt(3.0 * neighbours / (4.0 * pi * 4.0)); }

struct LatticeSums {
  double density_error = 0;   // max |rho / rho_0 - 1| over the interior points
  double gradient_error = 0;  // max |(1/3) tr sum_j V_j (x_j - x_i) (grad_i W_ij)^T - 1|
};

// The density by the simulation's own routine (hydro::compute_density) and the consistency of
// the gradient estimate for a linear field, sum_j V_j (x_j - x_i) grad_i W_ij = I.
template <class Kernel>
LatticeSums lattice_sums(double neighbours) {
  const double h = support_for(neighbours);
  Lattice lattice = fcc_block(h + 1.5);
  Particles& p = lattice.particles;
  for (auto& hi : p.smoothing_length) hi = h;
  tree::NeighbourLists lists;
  tree::find_neighbours(lattice.octree, p.position, p.smoothing_length, lists);
  hydro::compute_density<Kernel>(p, lists);
  LatticeSums sums;
  for (const std::size_t i : lattice.interior) {
    sums.density_error = std::max(sums.density_error, std::abs(p.density[i] - 1.0));
    double trace = 0;  // sum V (x_j - x_i).(grad_i W) = -sum V r^2 gradient_factor
    for (const std::uint32_t j : lists.of(i)) {
      const double r2 = (p.position[j] - p.position[i]).squaredNorm();
      trace -= fcc_cell_volume * r2 * Kernel::gradient_factor(r2, h);
    }
    sums.gradient_error = std::max(sums.gradient_error, std::abs(trace / 3.0 - 1.0));
  }
  return sums;
}

// The lattice sums' exact errors are sum_{G != 0} F(|G|) over the reciprocal lattice (Poisson
// summation, analytic::radial_fourier_transform); their bounds are the sums of |F|. The fcc
// lattice of cubic cell 1 has the body-centred reciprocal lattice G = 2 pi (k1, k2, k3) with the
// k all even or all odd. The shells up to |k_i| <= 24 are summed (one transform each); beyond,
// |F| <= A k^-4 (the slowest decay of these kernels, from a kink of f: spiky's -r W'/3 at r = 0),
// A the largest |F| k^4 among the outer shells, and the vectors per unit k-space volume,
// V_cell / (2 pi)^3, turn the rest into the tail V_cell / (2 pi)^3 4 pi A / k_max.
double poisson_bound(const analytic::RadialFunction& f, double h) {
  constexpr int reach = 24;
  std::vector<int> shell_count(3 * reach * reach + 1, 0);
  for (int i = -reach; i <= reach; ++i)
    for (int j = -reach; j <= reach; ++j)
      for (int k = -reach; k <= reach; ++k) {
        const bool all_even = i % 2 == 0 && j % 2 == 0 && k % 2 == 0;
        const bool all_odd = i % 2 != 0 && j % 2 != 0 && k % 2 != 0;
        if ((all_even || all_odd) && (i != 0 || j != 0 || k != 0))
          ++shell_count[i * i + j * j + k * k];
      }
  const double k_max = 2 * pi * reach;  // the whole cube's inscribed sphere is complete
  double bound = 0, decay = 0;
  for (std::size_t s2 = 1; s2 < shell_count.size(); ++s2) {
    const double k = 2 * pi * std::sqrt(static_cast<double>(s2));
    if (shell_count[s2] == 0 || k > k_max) continue;
    const double transform = std::abs(analytic::radial_fourier_transform(f, k, h));
    bound += shell_count[s2] * transform;
    if (k > 0.8 * k_max) decay = std::max(decay, transform * std::pow(k, 4));
  }
  return bound + fcc_cell_volume / std::pow(2 * pi, 3) * 4 * pi * decay / k_max;
}

template <class Kernel>
LatticeSums lattice_bounds(double neighbours) {
  const double h = support_for(neighbours);
  const auto w = [](double r, double hh) { return Kernel::value(r * r, hh); };
  const auto moment = [](double r, double hh) {
    return -r * r * Kernel::gradient_factor(r * r, hh) / 3.0;
  };
  return {poisson_bound(w, h), poisson_bound(moment, h)};
}

// The simulation's neighbour target (thesis §3.3) and a scan around it for the chart.
constexpr double simulation_neighbours = 57;
const std::vector<double> neighbour_scan = {20, 30, 40, 57, 80, 120, 170};

template <class Kernel>
void add_kernel(report::Case& c, report::Chart& density_chart, report::Chart& gradient_chart,
                report::Chart& shape_chart, bool density_kernel) {
  const Stopwatch clock;
  const std::string name = Kernel::name;
  const auto w = [](double r, double h) { return Kernel::value(r * r, h); };
  const auto dw = [](double r, double h) { return r * Kernel::gradient_factor(r * r, h); };

  // Normalisation, thesis eq. (16), at three very different support radii.
  double normalisation_error = 0;
  for (const double h : {1e-3, 1.0, 4.2e5})
    normalisation_error =
        std::max(normalisation_error, std::abs(analytic::kernel_volume_integral(w, h) - 1.0));
  c.checks.push_back(make_check(
      {.name = name + "_normalisation",
       .metric = "|int W dV - 1| by adaptive quadrature (GSL CQUAD), h = 1e-3, 1, "
                 "4.2e5",
       .value = normalisation_error,
       .comparison = report::Comparison::at_most,
       .tolerance = 1e-10,
       .reason =
           "quadrature to relative accuracy 1e-11 of a polynomial or piecewise polynomial in r: "
           "anything above 1e-10 is a wrong constant, not round-off",
       .seconds = clock.seconds(),
       .noise = 1.0}));

  // The gradient is the derivative of W: pointwise against a central difference, and in the
  // integral identities (1/3) int r.grad W dV = -1 and int |grad W| dV = 8 pi int r W dr.
  double pointwise = 0;
  const double h = 1.3;
  for (double q = 0.01; q < 0.995; q += 0.0137) {
    const double r = q * h, delta = 1e-6 * h;
    const double numeric = (w(r + delta, h) - w(r - delta, h)) / (2 * delta);
    const double scale = std::abs(dw(0.5 * h, h)) + std::abs(numeric);
    if (q == 0.5) continue;  // M4's third-derivative kink sits exactly here
    pointwise = std::max(pointwise, std::abs(dw(r, h) - numeric) / scale);
  }
  const double moment_error = std::abs(analytic::kernel_gradient_moment(dw, h) + 1.0);
  const double norm_error =
      std::abs(analytic::kernel_gradient_norm_integral(dw, h) /
                   analytic::kernel_gradient_norm_from_kernel(w, h) -
               1.0);
  c.checks.push_back(make_check(
      {.name = name + "_gradient",
       .metric = "max of: pointwise |dW/dr - central difference| (73 radii), "
                 "|(1/3) int r.grad W dV + 1|, |int |grad W| dV / (8 pi int r W dr) - 1|",
       .value = std::max({pointwise, moment_error, norm_error}),
       .comparison = report::Comparison::at_most,
       .tolerance = 1e-7,
       .reason = "the central difference of step 1e-6 h has truncation error ~1e-12 and round-off "
                 "~1e-16 / 1e-6 = 1e-10 relative; a wrong factor or sign in the gradient is O(1)",
       .seconds = clock.seconds(),
       .noise = 1.0}));

  // Lattice sums at the simulation's 57 neighbours, against the second-order lattice bound.
  const LatticeSums sums = lattice_sums<Kernel>(simulation_neighbours);
  const LatticeSums bounds = lattice_bounds<Kernel>(simulation_neighbours);
  if (density_kernel)
    c.checks.push_back(
        make_check({.name = name + "_lattice_density",
                    .metric = "max |rho_SPH / rho - 1| on a uniform fcc lattice at 57 neighbours "
                              "(hydro::compute_density)",
                    .value = sums.density_error,
                    .comparison = report::Comparison::at_most,
                    .tolerance = bounds.density_error,
                    .reason = fmt::format(
                        "by Poisson's summation formula the lattice sum misses the integral by "
                        "exactly sum_(G != 0) W^(G) over the reciprocal lattice; the bound is "
                        "sum |W^(G)|, which falls as the kernel's transform does at G h ~ 2 pi "
                        "h / spacing (a resolution-dependent bound): {:.3g} at 57",
                        bounds.density_error),
                    .seconds = clock.seconds(),
                    .noise = 0.2}));
  c.checks.push_back(make_check(
      {.name = name + "_lattice_gradient",
       .metric = "max |(1/3) tr sum_j V_j (x_j - x_i) grad_i W_ij - 1| on the lattice at 57 "
                 "neighbours: the "
                 "normalisation of the SPH gradient of a linear field (1 in the continuum)",
       .value = sums.gradient_error,
       .comparison = report::Comparison::at_most,
       .tolerance = bounds.gradient_error,
       .reason = fmt::format(
           "the same Poisson bound for f = -r W'(r) / 3, whose integral is the "
           "normalisation 1: {:.3g} at 57 (a pressure force off by this fraction biases "
           "hydrostatic equilibria as much)",
           bounds.gradient_error),
       .seconds = clock.seconds(),
       .noise = 0.2}));

  std::vector<double> density_errors, gradient_errors, density_bounds, gradient_bounds;
  for (const double neighbours : neighbour_scan) {
    const LatticeSums s = lattice_sums<Kernel>(neighbours);
    const LatticeSums b = lattice_bounds<Kernel>(neighbours);
    density_errors.push_back(std::max(s.density_error, 1e-6));
    gradient_errors.push_back(std::max(s.gradient_error, 1e-6));
    density_bounds.push_back(b.density_error);
    gradient_bounds.push_back(b.gradient_error);
  }
  density_chart.series.push_back(points(name, neighbour_scan, density_errors));
  density_chart.series.push_back(line(name + " bound", neighbour_scan, density_bounds));
  gradient_chart.series.push_back(points(name, neighbour_scan, gradient_errors));
  gradient_chart.series.push_back(line(name + " bound", neighbour_scan, gradient_bounds));

  std::vector<double> q, value, slope;
  for (int k = 0; k <= 100; ++k) {
    q.push_back(k / 100.0);
    value.push_back(w(k / 100.0, 1.0));
    slope.push_back(dw(k / 100.0, 1.0));
  }
  shape_chart.series.push_back(line(name + " W h^3", q, value));
  shape_chart.series.push_back(line(name + " h^4 dW/dr", q, slope));
}

}  // namespace

report::Case kernel_case(const Context& context) {
  report::Case c;
  c.name = "kernel_consistency";
  c.description =
      "Every kernel of sim/kernels: poly6 (thesis eq. 22, the density kernel), spiky (eq. 23-24, "
      "the pressure-gradient kernel), the M4 cubic spline (Monaghan & Lattanzio 1985, one "
      "kernel for both) and Wendland's C2 and C4 functions (Dehnen & Aly 2012, likewise for "
      "both). Each must integrate to one (eq. 16), its gradient must be the "
      "derivative of its value, and on a uniform face-centred cubic lattice at the simulation's "
      "57 neighbours the SPH density (the simulation's own summation routine) and the "
      "normalisation of the SPH gradient of a linear field must be exact to the lattice's "
      "second-order quadrature bound. Spiky's lattice density is not checked: it is not a "
      "density kernel (its cusp puts 11 % too much weight on the particle itself at 57 "
      "neighbours; see the chart).";
  report::Chart density_chart{"Lattice density error against neighbour number", "neighbours in h",
                              "max |rho_SPH / rho - 1|", true, true, {},
                              "Points: the SPH density of a uniform lattice; lines: the bound "
                              "from Poisson's summation formula, sum |W^(G)| over the reciprocal "
                              "lattice. Spiky's cusp makes it a poor density kernel (thesis "
                              "§3.5.1 uses poly6)."};
  report::Chart gradient_chart{
      "Normalisation of the SPH gradient against neighbour number", "neighbours in h",
      "max |(1/3) tr sum V (x_j - x_i) grad W - 1|", true, true, {},
      "How far the SPH gradient of a linear field is from exact on a lattice. Spiky's is 3.7 % "
      "short at 57 neighbours: the thesis's pressure force is that much too weak, which is why "
      "its relaxed polytropes sit slightly too compact (polytrope_equilibrium)."};
  report::Chart shape_chart{"Kernel shapes (support radius h = 1)",
                            "r / h",
                            "W h^3, h^4 dW/dr",
                            false,
                            false,
                            {},
                            "The five kernels and their radial derivatives: the slopes of all "
                            "but spiky vanish at r = 0, spiky's does not (thesis §3.5.2); at "
                            "equal support the Wendland kernels are more centrally concentrated "
                            "than poly6 and M4, which is why they want more neighbours."};
  if (context.fault() == Fault::kernel_normalisation)
    add_kernel<Misnormalised<kernels::Poly6>>(c, density_chart, gradient_chart, shape_chart, true);
  else
    add_kernel<kernels::Poly6>(c, density_chart, gradient_chart, shape_chart, true);
  add_kernel<kernels::Spiky>(c, density_chart, gradient_chart, shape_chart, false);
  add_kernel<kernels::CubicSpline>(c, density_chart, gradient_chart, shape_chart, true);
  add_kernel<kernels::WendlandC2>(c, density_chart, gradient_chart, shape_chart, true);
  add_kernel<kernels::WendlandC4>(c, density_chart, gradient_chart, shape_chart, true);
  c.charts = {density_chart, gradient_chart, shape_chart};
  return c;
}

}  // namespace sphlab::validation
