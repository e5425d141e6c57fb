#include "validate/cases/measures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "sim/gravity/softening.hpp"
#include "sim/ic/sphere.hpp"

namespace sphlab::validation {

std::vector<std::size_t> radial_order(const Particles& p) {
  const Vec3 centre = ic::centre_of_mass(p);
  std::vector<double> r2(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) r2[i] = (p.position[i] - centre).squaredNorm();
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return r2[a] < r2[b]; });
  return order;
}

double radius_enclosing(const analytic::PolytropeProfile& profile, double mass_fraction) {
  const double mass = profile.star().mass;
  double lo = 0, hi = profile.star().radius;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (profile.enclosed_mass(mid) < mass_fraction * mass ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double rms_density_error(const Particles& p, const analytic::PolytropeProfile& profile) {
  const std::vector<std::size_t> order = radial_order(p);
  double total = 0;
  for (const double m : p.mass) total += m;
  double inside = 0, sum2 = 0;
  for (const std::size_t i : order) {
    const double m = (inside + 0.5 * p.mass[i]) / total;
    inside += p.mass[i];
    const double error = p.density[i] - profile.density(radius_enclosing(profile, m));
    sum2 += error * error;
  }
  return std::sqrt(sum2 / static_cast<double>(p.size())) / profile.star().central_density;
}

Profile binned_density(const Particles& p, std::size_t bins) {
  const std::vector<std::size_t> order = radial_order(p);
  const Vec3 centre = ic::centre_of_mass(p);
  Profile out;
  const std::size_t per_bin = std::max<std::size_t>(order.size() / bins, 1);
  for (std::size_t start = 0; start + per_bin <= order.size(); start += per_bin) {
    double r = 0, rho = 0;
    for (std::size_t k = start; k < start + per_bin; ++k) {
      r += (p.position[order[k]] - centre).norm();
      rho += p.density[order[k]];
    }
    out.radius.push_back(r / static_cast<double>(per_bin));
    out.density.push_back(rho / static_cast<double>(per_bin));
  }
  return out;
}

double lagrangian_radius(const Particles& p, double mass_fraction) {
  const std::vector<std::size_t> order = radial_order(p);
  const Vec3 centre = ic::centre_of_mass(p);
  double total = 0;
  for (const double m : p.mass) total += m;
  double inside = 0;
  for (const std::size_t i : order) {
    inside += p.mass[i];
    if (inside >= mass_fraction * total) return (p.position[i] - centre).norm();
  }
  return order.empty() ? 0.0 : (p.position[order.back()] - centre).norm();
}

double central_density(const Particles& p) {
  const std::vector<std::size_t> order = radial_order(p);
  const std::size_t count = std::min(order.size(), std::max<std::size_t>(8, order.size() / 50));
  double sum = 0;
  for (std::size_t k = 0; k < count; ++k) sum += p.density[order[k]];
  return count > 0 ? sum / static_cast<double>(count) : 0.0;
}

double bound_mass_fraction(const Particles& p, double G, double softening, double seed_radius) {
  const std::size_t n = p.size();
  if (n == 0) return 0;
  const double eps2 = softening * softening;
  // Potentials of the whole set: the seed is the deepest point of the largest clump.
  auto potentials = [&](const std::vector<char>& member) {
    std::vector<double> phi(n, 0.0);
    const auto count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(dynamic, 64)
    for (std::ptrdiff_t i = 0; i < count; ++i) {
      double sum = 0;
      for (std::size_t j = 0; j < n; ++j) {
        if (!member[j] || j == static_cast<std::size_t>(i)) continue;
        sum -= G * p.mass[j] *
               gravity::plummer((p.position[j] - p.position[i]).squaredNorm(), eps2).inverse_distance;
      }
      phi[i] = sum;
    }
    return phi;
  };
  std::vector<char> member(n, 1);
  const std::vector<double> phi_all = potentials(member);
  const std::size_t deepest =
      static_cast<std::size_t>(std::min_element(phi_all.begin(), phi_all.end()) - phi_all.begin());
  for (std::size_t i = 0; i < n; ++i)
    member[i] = (p.position[i] - p.position[deepest]).norm() <= seed_radius;

  double total = 0;
  for (const double m : p.mass) total += m;
  for (int pass = 0; pass < 50; ++pass) {
    double mass = 0;
    Vec3 momentum = Vec3::Zero();
    for (std::size_t i = 0; i < n; ++i)
      if (member[i]) {
        mass += p.mass[i];
        momentum += p.mass[i] * p.velocity[i];
      }
    if (mass <= 0) return 0;
    const Vec3 v_cm = momentum / mass;
    const std::vector<double> phi = potentials(member);
    std::vector<char> next(n);
    for (std::size_t i = 0; i < n; ++i)
      next[i] = 0.5 * (p.velocity[i] - v_cm).squaredNorm() + phi[i] < 0;
    if (next == member) break;
    member.swap(next);
  }
  double bound = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (member[i]) bound += p.mass[i];
  return bound / total;
}

namespace {

// Index of each particle's nearest other particle (brute force: the sets here are small).
std::vector<std::size_t> nearest_neighbours(const Particles& p) {
  const std::size_t n = p.size();
  std::vector<std::size_t> nearest(n, 0);
  const auto count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t i = 0; i < count; ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < n; ++j) {
      if (j == static_cast<std::size_t>(i)) continue;
      const double d2 = (p.position[j] - p.position[i]).squaredNorm();
      if (d2 < best) {
        best = d2;
        nearest[i] = j;
      }
    }
  }
  return nearest;
}

}  // namespace

std::vector<double> nearest_neighbour_ratios(const Particles& p) {
  const std::vector<std::size_t> nearest = nearest_neighbours(p);
  std::vector<double> ratios(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double spacing = std::cbrt(p.mass[i] / p.density[i]);
    ratios[i] = (p.position[nearest[i]] - p.position[i]).norm() / spacing;
  }
  return ratios;
}

double cross_body_fraction(const Particles& p) {
  if (p.size() < 2) return 0;
  const std::vector<std::size_t> nearest = nearest_neighbours(p);
  std::size_t crossed = 0;
  for (std::size_t i = 0; i < p.size(); ++i) crossed += p.body[nearest[i]] != p.body[i];
  return static_cast<double>(crossed) / static_cast<double>(p.size());
}

Histogram histogram(const std::vector<double>& values, double lo, double hi, std::size_t bins) {
  Histogram h;
  const double width = (hi - lo) / static_cast<double>(bins);
  std::vector<double> counts(bins, 0.0);
  for (const double v : values) {
    if (!(v >= lo && v < hi)) continue;
    counts[std::min(bins - 1, static_cast<std::size_t>((v - lo) / width))] += 1;
  }
  for (std::size_t b = 0; b < bins; ++b) {
    h.centre.push_back(lo + (static_cast<double>(b) + 0.5) * width);
    h.fraction.push_back(values.empty() ? 0.0 : counts[b] / static_cast<double>(values.size()));
  }
  return h;
}

Spread spread(const std::vector<double>& values) {
  Spread s;
  if (values.empty()) return s;
  for (const double v : values) s.mean += v;
  s.mean /= static_cast<double>(values.size());
  for (const double v : values) s.deviation += (v - s.mean) * (v - s.mean);
  s.deviation = std::sqrt(s.deviation / static_cast<double>(values.size()));
  return s;
}

double log_log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double lx = std::log(x[k]), ly = std::log(y[k]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  const double denominator = n * sxx - sx * sx;
  return denominator != 0 ? (n * sxy - sx * sy) / denominator : 0.0;
}

}  // namespace sphlab::validation
