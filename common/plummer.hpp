// The Plummer (1911) sphere: its profile, and one sampler of its positions that the gravity
// benchmarks' point sets (sim/ic/distributions) and the render bench (render/bench) share.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace sphlab {

// Density of a Plummer sphere of unit mass and scale radius a at radius r:
// 3 / (4 pi a^3) (1 + r^2 / a^2)^(-5/2).
double plummer_density(double r, double scale_radius = 1.0);

// The fraction of its mass within radius r: M(r) = r^3 / (r^2 + a^2)^(3/2).
double plummer_mass_within(double r, double scale_radius = 1.0);

// A direction uniformly distributed on the unit sphere: z uniform in [-1, 1) and the azimuth
// uniform in [-pi, pi) (Archimedes' hat-box theorem: equal heights of a sphere hold equal areas).
std::array<double, 3> random_direction(std::mt19937_64& random);

// `n` positions of a Plummer sphere of scale radius a, from `seed`: the enclosed mass inverted
// (Aarseth, Hénon & Wielen 1974, A&A 37, 183), r = a / sqrt(X^(-2/3) - 1) for X uniform in
// [0, max_mass_fraction), each in a random_direction(). Cutting off the outer mass keeps the
// far tail (M(r) -> 1 only as r -> infinity) from scattering points absurdly far away.
std::vector<std::array<double, 3>> plummer_positions(std::size_t n, std::uint64_t seed,
                                                     double scale_radius,
                                                     double max_mass_fraction);

}  // namespace sphlab
