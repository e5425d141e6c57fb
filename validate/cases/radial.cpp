#include "validate/cases/radial.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/constants.hpp"
#include "validate/cases/box_runs.hpp"
#include "validate/cases/checks.hpp"

namespace sphlab::validation {

PhysicsConfig cube_physics(const GasCube& cube, const HydroMethod& method) {
  PhysicsConfig physics = box_physics(method, cube.gamma,
                                      {.periodic = true,
                                       .origin = Vec3::Constant(-cube.half_side),
                                       .box = Vec3::Constant(2 * cube.half_side)});
  physics.timestep.courant = cube.courant;
  return physics;
}

ic::RegionSpec cube_region(const GasCube& cube) {
  ic::RegionSpec region;
  region.lower = Vec3::Constant(-cube.half_side);
  region.upper = Vec3::Constant(cube.half_side);
  region.lattice = cube.lattice;
  region.density = cube.density;
  region.internal_energy = cube.pressure / ((cube.gamma - 1) * cube.density);
  return region;
}

double cube_particle_mass(const GasCube& cube) {
  const double side = 2 * cube.half_side;
  return cube.density * side * side * side /
         (std::pow(cube.cells, 3) * static_cast<double>(ic::points_per_cell(cube.lattice)));
}

CubeStart cube_start(const GasCube& cube, const HydroMethod& method,
                     const std::function<void(ic::RegionSpec&)>& shape) {
  CubeStart start{cube_physics(cube, method), cube_particle_mass(cube), {}};
  ic::RegionSpec region = cube_region(cube);
  shape(region);
  start.gas = ic::fill_region(region, start.mass, method.hydro.smoothing.target_neighbours);
  return start;
}

RadialSamples radial_samples(const Particles& gas, const Vec3& centre) {
  std::vector<std::size_t> order(gas.size());
  std::vector<double> r(gas.size());
  for (std::size_t i = 0; i < gas.size(); ++i) r[i] = (gas.position[i] - centre).norm();
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return r[a] < r[b]; });
  RadialSamples s;
  for (const std::size_t i : order) {
    const Vec3 offset = gas.position[i] - centre;
    s.radius.push_back(r[i]);
    s.density.push_back(gas.density[i]);
    s.pressure.push_back(gas.pressure[i]);
    s.velocity.push_back(r[i] > 0 ? gas.velocity[i].dot(offset) / r[i] : 0.0);
    s.internal_energy.push_back(gas.internal_energy[i]);
  }
  return s;
}

ShellProfile shell_means(const RadialSamples& samples, double width, double r_max) {
  const auto shells = static_cast<std::size_t>(std::ceil(r_max / width));
  std::vector<double> r_sum(shells, 0), rho_sum(shells, 0), count(shells, 0);
  for (std::size_t k = 0; k < samples.radius.size() && samples.radius[k] < r_max; ++k) {
    const auto shell = std::min(shells - 1, static_cast<std::size_t>(samples.radius[k] / width));
    r_sum[shell] += samples.radius[k];
    rho_sum[shell] += samples.density[k];
    count[shell] += 1;
  }
  ShellProfile p;
  for (std::size_t k = 0; k < shells; ++k)
    if (count[k] > 0) {
      p.radius.push_back(r_sum[k] / count[k]);
      p.density.push_back(rho_sum[k] / count[k]);
    }
  return p;
}

double crossing_from_outside(const ShellProfile& p, double level) {
  if (p.radius.size() < 2) return report::not_a_number;
  const bool outside_above = p.density.back() > level;
  for (std::size_t k = p.radius.size() - 1; k-- > 0;)
    if ((p.density[k] > level) != outside_above) {
      const double f = (level - p.density[k + 1]) / (p.density[k] - p.density[k + 1]);
      return p.radius[k + 1] + f * (p.radius[k] - p.radius[k + 1]);
    }
  return report::not_a_number;
}

double peak_radius(const ShellProfile& p) {
  if (p.radius.empty()) return report::not_a_number;
  const auto k = static_cast<std::size_t>(std::max_element(p.density.begin(), p.density.end()) -
                                          p.density.begin());
  if (k == 0 || k + 1 == p.radius.size()) return p.radius[k];
  // The vertex of the parabola through (r_{k-1}, rho_{k-1}), (r_k, rho_k), (r_{k+1}, rho_{k+1}).
  const double x0 = p.radius[k - 1], x1 = p.radius[k], x2 = p.radius[k + 1];
  const double y0 = p.density[k - 1], y1 = p.density[k], y2 = p.density[k + 1];
  const double a = ((y2 - y1) / (x2 - x1) - (y1 - y0) / (x1 - x0)) / (x2 - x0);
  const double b = (y1 - y0) / (x1 - x0) - a * (x0 + x1);
  const double vertex = a < 0 ? -b / (2 * a) : x1;
  return std::clamp(vertex, x0, x2);
}

namespace {

// Simpson's rule on n (even) intervals of [a, b].
template <class F>
double simpson(const F& f, double a, double b, int n) {
  const double step = (b - a) / n;
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * f(a + i * step);
  return sum * step / 3;
}

}  // namespace

std::vector<double> kernel_smoothed(const std::function<double(double)>& f,
                                    const std::vector<double>& radii, double h,
                                    kernels::KernelName kernel, double jump, double r_max) {
  // G tabulated once, Simpson's rule in each of 2048 intervals of [0, h] (the kernels are
  // polynomials in s / h there), linear in between.
  constexpr int table = 2048;
  std::vector<double> g(table + 1, 0.0);
  kernels::with_kernel(kernel, [&](auto w) {
    const auto integrand = [&](double s) { return decltype(w)::value(s * s, h) * s; };
    for (int i = 1; i <= table; ++i)
      g[i] = g[i - 1] + simpson(integrand, h * (i - 1) / table, h * i / table, 4);
  });
  const auto cumulative = [&](double x) {
    const double at = std::clamp(x / h, 0.0, 1.0) * table;
    const int i = std::min(static_cast<int>(at), table - 1);
    return g[i] + (at - i) * (g[i + 1] - g[i]);
  };
  // The outer integral is split at the jump, so that Simpson's rule never straddles it.
  const double top = r_max + h;
  const auto f_at = [&](double r) { return f(std::min(r, r_max)); };
  std::vector<double> out;
  for (const double r : radii) {
    const auto integrand = [&](double rp) {
      return f_at(rp) * rp * (cumulative(std::min(r + rp, h)) - cumulative(std::abs(r - rp)));
    };
    const double lo = std::max(0.0, r - h), hi = std::min(top, r + h);
    double sum = 0;
    if (jump > lo && jump < hi)
      sum = simpson(integrand, lo, std::nextafter(jump, 0.0), 200) +
            simpson(integrand, std::nextafter(jump, top), hi, 200);
    else
      sum = simpson(integrand, lo, hi, 400);
    out.push_back(2 * constants::pi / r * sum);
  }
  return out;
}

FrontFit fit_front_shift(const ShellProfile& profile, const std::vector<double>& grid,
                         const std::vector<double>& smoothed, double ambient, double r_lo,
                         double r_hi, double max_shift) {
  const double first = grid.front(), step = grid[1] - grid[0];
  const auto model = [&](double r) {
    const double at = (r - first) / step;
    if (at < 0 || at >= static_cast<double>(grid.size() - 1)) return ambient;
    const auto i = static_cast<std::size_t>(at);
    return smoothed[i] + (at - static_cast<double>(i)) * (smoothed[i + 1] - smoothed[i]);
  };
  // For a shift d the best scale is linear least squares; the residual is then searched in d on
  // a grid a tenth of the model's spacing fine, and refined by the parabola through its least.
  const auto residual = [&](double d, double* scale) {
    double fg = 0, ff = 0, gg = 0;
    for (std::size_t k = 0; k < profile.radius.size(); ++k) {
      const double r = profile.radius[k];
      if (r < r_lo || r > r_hi) continue;
      const double m = model(r - d) - ambient, y = profile.density[k] - ambient;
      fg += m * y;
      ff += m * m;
      gg += y * y;
    }
    const double a = ff > 0 ? fg / ff : 0;
    if (scale) *scale = a;
    return gg - a * fg;
  };
  const double fine = 0.1 * step;
  const int steps = static_cast<int>(std::ceil(max_shift / fine));
  int best = -steps;
  double least = residual(-steps * fine, nullptr);
  for (int i = -steps + 1; i <= steps; ++i) {
    const double e = residual(i * fine, nullptr);
    if (e < least) least = e, best = i;
  }
  double d = best * fine;
  if (best > -steps && best < steps) {
    const double e0 = residual((best - 1) * fine, nullptr),
                 e2 = residual((best + 1) * fine, nullptr);
    const double curvature = e0 - 2 * least + e2;
    if (curvature > 0) d += 0.5 * fine * (e0 - e2) / curvature;
  }
  FrontFit fit;
  fit.shift = d;
  residual(d, &fit.scale);
  return fit;
}

double l1_norm(const RadialSamples& samples, const std::vector<double>& field, double r_max,
               const std::function<double(double)>& exact, double scale) {
  double sum = 0;
  std::size_t n = 0;
  for (; n < samples.radius.size() && samples.radius[n] < r_max; ++n)
    sum += std::abs(field[n] - exact(samples.radius[n]));
  return n > 0 ? sum / (static_cast<double>(n) * scale) : report::not_a_number;
}

double mean_within(const RadialSamples& samples, const std::vector<double>& field, double r,
                   std::size_t fewest) {
  std::size_t n = 0;
  while (n < samples.radius.size() && (samples.radius[n] < r || n < fewest)) ++n;
  if (n == 0) return report::not_a_number;
  return std::accumulate(field.begin(), field.begin() + static_cast<std::ptrdiff_t>(n), 0.0) /
         static_cast<double>(n);
}

report::Series thinned(std::string label, const std::vector<double>& x,
                       const std::vector<double>& y, double x_max, std::size_t most) {
  std::size_t n = 0;
  while (n < x.size() && x[n] < x_max) ++n;
  const std::size_t step = std::max<std::size_t>(1, n / most);
  std::vector<double> xs, ys;
  for (std::size_t k = 0; k < n; k += step) {
    xs.push_back(x[k]);
    ys.push_back(y[k]);
  }
  return points(std::move(label), std::move(xs), std::move(ys));
}

report::Check energy_check(const HydroMethod& method, int cells, double t, double error,
                           const std::string& why) {
  return make_check({.name = fmt::format("{}_energy", method.name),
                     .metric = fmt::format("relative energy error to t = {:g}, {} at n = {}", t,
                                           method.name, cells),
                     .value = error,
                     .tolerance = 5e-3,
                     .reason = "the conservation ledger's bound for a second-order step at C = 0.3 "
                               "(conservation.cpp); " +
                               why,
                     .seconds = 0,
                     .noise = 0.5});
}

report::Chart speed_accuracy_chart(const std::string& test, const std::string& l1_label,
                                   const std::vector<MethodCost>& methods) {
  report::Chart chart{fmt::format("{}: accuracy against cost", test),
                      "wall time of the run (s)",
                      l1_label,
                      true,
                      true,
                      {},
                      ""};
  const MethodCost* best = nullptr;
  std::size_t best_k = 0;
  for (const MethodCost& m : methods) {
    chart.series.push_back(points(m.label, m.seconds, m.l1));
    for (std::size_t k = 0; k < m.l1.size(); ++k)
      if (!best || m.l1[k] < best->l1[best_k]) {
        best = &m;
        best_k = k;
      }
  }
  chart.caption =
      best ? fmt::format(
                 "Each point one run (lattice cells per side at each resolution rising "
                 "left to right); lower is more accurate, left is cheaper. The smallest "
                 "L1, {:.4f}, was {} at {} cells per side in {:.1f} s.",
                 best->l1[best_k], best->label, best->cells[best_k], best->seconds[best_k])
           : "No runs.";
  return chart;
}

}  // namespace sphlab::validation
