#pragma once

// What the spherical hydro tests (the Sedov-Taylor blast, Noh's implosion) measure on a particle
// set about a centre: profiles in spherical shells, where a front crosses a level, L1 norms
// against an exact radial solution, and the speed-against-accuracy chart that every standard
// test draws for the compared methods.
#include <functional>
#include <string>
#include <vector>

#include "sim/core/particles.hpp"
#include "sim/core/vec.hpp"
#include "sim/ic/region.hpp"
#include "sim/kernels/kernel_choice.hpp"
#include "sim/run/config.hpp"
#include "validate/cases/hydro_methods.hpp"
#include "validate/cases/options.hpp"
#include "validate/report/report.hpp"

namespace sphlab::validation {

// A uniform gas filling a periodic cube of side 2 half_side centred on the origin, as both tests
// start: the physics (an ideal gas of gamma, no gravity, the method's hydro, KDK leapfrog with
// global steps at the Courant number) and the region (the lattice with `cells` cells per side,
// the density, u from the pressure; at rest, its field and blast for the caller to set).
struct GasCube {
  double half_side = 1, gamma = 5.0 / 3.0, courant = 0.3, density = 1, pressure = 0;
  ic::Lattice lattice = ic::Lattice::fcc;
  int cells = 10;
};
// A test's cube from its settings' gamma, Courant number and lattice.
template <class Settings>
GasCube gas_cube(const Settings& settings, double half_side, double density, double pressure,
                 int cells) {
  return {half_side, settings.gamma, settings.courant, density, pressure, settings.lattice, cells};
}
PhysicsConfig cube_physics(const GasCube& cube, const HydroMethod& method);
ic::RegionSpec cube_region(const GasCube& cube);
// The particle mass that puts the lattice at the cube's density: rho V / (k n^3).
double cube_particle_mass(const GasCube& cube);
// The cube's gas, its region given its field or blast by `shape`, ready to run: the physics,
// the particle mass and the particles.
struct CubeStart {
  PhysicsConfig physics;
  double mass = 0;
  Particles gas;
};
CubeStart cube_start(const GasCube& cube, const HydroMethod& method,
                     const std::function<void(ic::RegionSpec&)>& shape);

// Every particle's distance from the centre and its density, pressure and radial velocity
// (positive outward), sorted by distance.
struct RadialSamples {
  std::vector<double> radius, density, pressure, velocity, internal_energy;
};
RadialSamples radial_samples(const Particles& gas, const Vec3& centre);

// Means over spherical shells of `width` from the centre out to r_max: each shell's mean radius
// and density (shells holding no particle are left out).
struct ShellProfile {
  std::vector<double> radius, density;
};
ShellProfile shell_means(const RadialSamples& samples, double width, double r_max);

// Where the profile, read from its outermost shell inward, first crosses `level` (linearly
// interpolated between the two shells either side); NaN if it never does. A shock running
// outward into, or inward from, undisturbed gas is found from the undisturbed side.
double crossing_from_outside(const ShellProfile& profile, double level);

// The radius of the profile's largest density, refined by the parabola through that shell and
// its two neighbours (the shell itself at either end).
double peak_radius(const ShellProfile& profile);

// A radial profile f(r) as an SPH density sum sees the mass it describes: convolved in three
// dimensions with the kernel of support radius h,
//   f_h(r) = int f(|r'|) W(|r - r'|, h) d^3 r' = (2 pi / r) int f(r') r' [G(min(r + r', h)) -
//            G(|r - r'|)] dr',   G(x) = int_0^x W(s, h) s ds,
// sampled at `radii` (each > 0). f is read on [0, r_max + h] (uniform beyond r_max, as an
// ambient gas is), split at `jump`, where f may be discontinuous (a shock).
std::vector<double> kernel_smoothed(const std::function<double(double)>& f,
                                    const std::vector<double>& radii, double h,
                                    kernels::KernelName kernel, double jump, double r_max);

// The shift d and scale A for which A (f_h(r - d) - ambient) best fits, in least squares, the
// shells' density less the ambient one, over the shells with r_lo <= r <= r_hi: where the SPH
// profile's front lies against the exact one smoothed as SPH smooths it. `smoothed` samples f_h
// on the uniform grid `grid` (linear in between, the ambient value outside); d is searched
// within +-max_shift.
struct FrontFit {
  double shift = 0, scale = 0;
};
FrontFit fit_front_shift(const ShellProfile& profile, const std::vector<double>& grid,
                         const std::vector<double>& smoothed, double ambient, double r_lo,
                         double r_hi, double max_shift);

// SPLASH's L1 (as sod_case): the mean over the particles within r_max of |f - f_exact(r)|,
// over `scale` (the exact profile's largest |f|); `field` one of the samples' own.
double l1_norm(const RadialSamples& samples, const std::vector<double>& field, double r_max,
               const std::function<double(double)>& exact, double scale);

// The mean of a field over the particles within r of the centre (at least `fewest` particles,
// the nearest, where fewer lie within r).
double mean_within(const RadialSamples& samples, const std::vector<double>& field, double r,
                   std::size_t fewest);

// Every k-th point of (x, y) with x below x_max, so that a chart holds at most `most` points.
report::Series thinned(std::string label, const std::vector<double>& x,
                       const std::vector<double>& y, double x_max, std::size_t most = 2000);

// The energy check of a method's finest run: its relative error to t within the conservation
// ledger's bound for a second-order step at C = 0.3, 5e-3 (conservation.cpp); `why` says what
// the shock does with the energy.
report::Check energy_check(const HydroMethod& method, int cells, double t, double error,
                           const std::string& why);

// A spherical test's settings for the tier: --quick runs the full run's coarsest resolution
// only.
template <class Settings>
Settings cube_settings(Tier tier) {
  Settings s;
  if (tier == Tier::quick) s.resolutions.resize(1);
  return s;
}

// One method's accuracy and cost at each resolution it ran, for the speed-against-accuracy
// chart: the same problem's L1 against the wall seconds of its runs.
struct MethodCost {
  std::string label;
  std::vector<int> cells;
  std::vector<double> seconds, l1;
};
// L1 against wall time, log-log, one point set per method; the caption names the test and
// says which method reached the smallest L1 for the least time.
report::Chart speed_accuracy_chart(const std::string& test, const std::string& l1_label,
                                   const std::vector<MethodCost>& methods);

}  // namespace sphlab::validation
