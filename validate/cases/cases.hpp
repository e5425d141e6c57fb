#pragma once

// The validation cases of `sphlab validate`. Each returns one report::Case (checks with metric,
// value, tolerance and the reason for it, and captioned charts); the settings say at what
// resolution, with defaults for each tier that registry.cpp uses and tests shrink.
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "sim/ic/region.hpp"
#include "validate/cases/context.hpp"
#include "validate/cases/hydro_methods.hpp"
#include "validate/report/report.hpp"

namespace sphlab::validation {

// Kernel normalisation and consistency (kernel_case.cpp).
report::Case kernel_case(const Context& context);

// Polytrope equilibrium (polytrope_case.cpp).
struct PolytropeRun {
  double index = 1;
  std::size_t particles = 1000;
};
struct PolytropeSettings {
  std::vector<PolytropeRun> stars;
  double hold_dynamical_times = 20;
};
PolytropeSettings polytrope_settings(Tier tier);
report::Case polytrope_case(Context& context, const PolytropeSettings& settings);

// Jeans collapse of uniform isothermal spheres (jeans_case.cpp).
struct JeansSettings {
  std::size_t particles = 1000;
  std::vector<double> mass_ratios = {0.25, 0.5, 2, 4};  // M / M_J (virial form): the checks
  std::vector<double> scan;       // M / M_J for the threshold: its bracket is then bisected
  int bisection_steps = 2;
  // Collapse = the half-mass radius falls to this fraction of its start (the mean density inside
  // it up by 1 / fraction^3) within `end_free_fall_times`. Not deeper: inside it the isothermal
  // core runs away (nothing stops it), and following it costs steps and energy accuracy.
  double end_free_fall_times = 3;
  double collapse_radius = 0.7;
};
JeansSettings jeans_settings(Tier tier);
report::Case jeans_case(Context& context, const JeansSettings& settings);

// Pressureless homologous collapse (cold_collapse_case.cpp).
struct ColdCollapseSettings {
  std::size_t particles = 2000;
  double softening = 0.01;  // Plummer length in units of the initial radius
  // Half the code's default: the energy error of the late collapse falls as C^3 here (5.4e-3 at
  // C = 0.3, 6.4e-4 at 0.15 for N = 1000), and at 0.3 it reaches the conservation bound.
  double courant = 0.15;
};
ColdCollapseSettings cold_collapse_settings(Tier tier);
report::Case cold_collapse_case(Context& context, const ColdCollapseSettings& settings);

// What one cold collapse measured (shared with the speed-accuracy charts).
struct ColdCollapseResult {
  double collapse_time = 0;  // fitted, in units of t_ff
  double curve_error = 0;    // rms |R/R0 - analytic| of the 90 %-mass radius before 0.9 t_ff
  double seconds = 0;
  std::vector<double> t, r10, r50, r90;  // t / t_ff and Lagrangian radii / their start
};
// The physics of a cold collapse: hydro off, direct gravity with the settings' softening and
// Courant number, G = 1; the studies vary the gravity method or the integrator from it.
PhysicsConfig cold_collapse_physics(const ColdCollapseSettings& settings);
ColdCollapseResult cold_collapse(Context& context, const ColdCollapseSettings& settings,
                                 const PhysicsConfig* physics_override = nullptr,
                                 bool record = true);

// Roche break-up of a fluid moon (roche_case.cpp).
struct RocheSettings {
  std::size_t particles = 1000;
  std::vector<double> distances = {0.6, 0.8, 1.2, 1.6};  // in units of the fluid Roche limit
  double orbits = 2;          // run time, in orbital periods at the distance
  int bisection_steps = 3;
  double bound_threshold = 0.5;  // disrupted: less than this fraction of the mass still bound
};
RocheSettings roche_settings(Tier tier);
report::Case roche_case(Context& context, const RocheSettings& settings);

// The moon's fate at one distance (in units of the fluid Roche limit).
struct RocheOutcome {
  double distance = 0;
  double bound_fraction = 0;
  bool disrupted = false;
  double seconds = 0;
  std::vector<double> t, bound;  // t / orbital period and the bound fraction then
};
RocheOutcome roche_orbit(Context& context, const RocheSettings& settings, double distance,
                         bool record = true);
// The critical distance by bisection between a disrupted and a surviving distance.
struct RocheBisection {
  double inside = 0, outside = 0;  // last disrupted and first surviving distance
  double critical() const { return 0.5 * (inside + outside); }
  double seconds = 0;
};
RocheBisection roche_bisection(Context& context, const RocheSettings& settings, double inside,
                               double outside);

// Sod's shock tube against the exact Riemann solution (sod_case.cpp).
struct SodMethod {
  std::string name = "thesis";       // an identifier: check names, the conservation ledger
  kernels::KernelSelection kernels;  // poly6 / spiky by default
  double neighbours = 57;
  ic::Lattice lattice = ic::Lattice::fcc;
  Integrator integrator = LeapfrogIntegrator{};
  double courant = 0.3;
  hydro::Formulation formulation = hydro::Formulation::thesis;
};
// The thesis's SPH (poly6 / spiky, 57 neighbours, Monaghan viscosity), the same with the
// Wendland C4 kernel at 200 neighbours, and that with the grad-h formulation (h from the
// density); all on fcc lattices with KDK leapfrog at C = 0.3.
SodMethod sod_thesis_method();
SodMethod sod_wendland_method();
SodMethod sod_grad_h_method();
struct SodSettings {
  // Lattice cells per unit length of the dense gas (even: the thin gas's cells are twice as long).
  std::vector<int> resolutions = {20, 40, 80};
  std::vector<SodMethod> methods = {sod_thesis_method()};
  double gamma = 5.0 / 3.0;
  double end_time = 0.2;
  // The full run's studies of where the thesis method fails, none when empty: the resolutions
  // of its cubic-lattice runs, and the Courant numbers tried with Beeman (largest first) at
  // beeman_cells.
  std::vector<int> cubic_resolutions;
  std::vector<double> beeman_courants;
  int beeman_cells = 80;
};
SodSettings sod_settings(Tier tier);
// Positions on the folded axis |x| where the density crosses each wave's level.
struct SodWaves {
  double shock = 0, contact = 0, fan = 0;
};
struct SodRun {
  int cells = 0;
  double spacing = 0;  // (m / rho)^(1/3) in the dense gas
  std::size_t particles = 0;
  long steps = 0;
  bool reached_end = false;  // stable to settings.end_time
  double l1_density = 0, l1_velocity = 0, l1_pressure = 0;
  SodWaves measured, exact, h_at;  // h_at: the mean support radius at each exact position
  // conservation_errors' measures from the start to the end, and |M - M_0| / M_0.
  double energy_error = 0, momentum_error = 0, mass_change = 0;
  double seconds = 0;
  std::vector<double> x, density, velocity, pressure;  // every particle, on the folded axis
};
// One tube with the method at `cells` to settings.end_time; `record`: into the ledger.
SodRun sod_tube(Context& context, const SodSettings& settings, const SodMethod& method, int cells,
                bool record = true);
report::Case sod_case(Context& context, const SodSettings& settings);

// The Sedov-Taylor blast wave against the similarity solution (sedov_case.cpp).
struct SedovSettings {
  // Lattice cells per side of the unit box (fcc: 4 n^3 particles).
  std::vector<int> resolutions = {10, 14, 20};
  std::vector<HydroMethod> methods = compared_hydro_methods();
  ic::Lattice lattice = ic::Lattice::fcc;
  double gamma = 5.0 / 3.0;
  double end_time = 0.05;
  double courant = 0.3;
  std::size_t blast_particles = 57;  // the deposit's share-holders (ic/blast.hpp)
};
SedovSettings sedov_settings(Tier tier);
struct SedovRun {
  int cells = 0;
  double spacing = 0;  // (m / rho)^(1/3)
  std::size_t particles = 0;
  long steps = 0;
  bool reached_end = false;
  double shock_radius = 0, exact_radius = 0;  // measured (the front's fit) and R(t) at the end
  double peak_density = 0;                    // the shells' largest mean density
  double peak_radius = 0;                     // where it lies
  double smoothed_peak_radius = 0;            // the peak of the exact profile, kernel-smoothed
  double front_smoothing = 0;                 // the support radius it was smoothed with
  double front_scale = 0;                     // the fit's scale of the smoothed profile's excess
  double l1_density = 0, l1_velocity = 0, l1_pressure = 0;
  double energy_error = 0, seconds = 0;
  std::vector<double> radius, density;  // every particle, sorted by radius
};
// One blast with the method at `cells` to settings.end_time; `record`: into the ledger.
SedovRun sedov_blast(Context& context, const SedovSettings& settings, const HydroMethod& method,
                     int cells, bool record = true);
report::Case sedov_case(Context& context, const SedovSettings& settings);

// Noh's implosion against its exact solution (noh_case.cpp).
struct NohSettings {
  // Lattice cells per side of the box [-1, 1]^3 (fcc: 4 n^3 particles).
  std::vector<int> resolutions = {10, 14, 20};
  std::vector<HydroMethod> methods = compared_hydro_methods();
  ic::Lattice lattice = ic::Lattice::fcc;
  double gamma = 5.0 / 3.0;
  double end_time = 0.6;  // the shock at 0.2, the solution valid within r < 0.4
  double courant = 0.3;
  // The plateau's inner edge in units of the exact shock radius: outside the wall-heated core.
  double core_fraction = 0.5;
};
NohSettings noh_settings(Tier tier);
struct NohRun {
  int cells = 0;
  double spacing = 0;  // (m / rho0)^(1/3)
  std::size_t particles = 0;
  long steps = 0;
  bool reached_end = false;
  std::vector<double> times, shock_radii;  // sampled over the run's last two thirds
  double shock_radius = 0, shock_speed = 0;
  double post_support = 0;  // the support radius at the plateau's density
  double plateau_inner = 0, plateau_outer = 0, plateau_density = 0;
  std::size_t plateau_particles = 0;
  double central_energy = 0, central_density = 0;  // the innermost 8 particles' means
  double l1_density = 0, energy_error = 0, seconds = 0;
  std::vector<double> radius, density;  // every particle, sorted by radius
};
// One implosion with the method at `cells` to settings.end_time; `record`: into the ledger.
NohRun noh_implosion(Context& context, const NohSettings& settings, const HydroMethod& method,
                     int cells, bool record = true);
report::Case noh_case(Context& context, const NohSettings& settings);
// Evrard's collapse against the 1D Lagrangian solution (evrard_case.cpp).
struct EvrardSettings {
  std::vector<std::size_t> resolutions = {1000, 3000, 10000};
  std::vector<HydroMethod> methods = compared_hydro_methods();
  // The 1D reference: this many shells, and half and a quarter of it for the extrapolation.
  std::size_t reference_shells = 1000;
  double end_time = 3;
  double sample_interval = 0.05;
  double courant = 0.3;
  // A method with a viscosity switch: its curves' rms deviation (over |E_0|) may be this many
  // times that of the same method with alpha fixed at the switch's floor (evrard_case.cpp).
  double band_over_floor = 1.25;
};
EvrardSettings evrard_settings(Tier tier);
// E_kin, E_th, E_pot of the 1D solution at the sample times, Richardson-extrapolated.
struct EvrardReference {
  std::size_t shells = 0;
  std::vector<double> time, kinetic, thermal, potential;
  double initial_energy = 0;
  double uncertainty = 0;        // largest change of the extrapolation from N/2 to N, over |E_0|
  double first_order_error = 0;  // largest |E(N) - E(N/2)| over |E_0|: the unextrapolated error
  double energy_error = 0;       // of the N-shell run, relative
  long steps = 0;
  double seconds = 0;
};
EvrardReference evrard_reference(const EvrardSettings& settings);
struct EvrardRun {
  std::string method;
  std::size_t particles = 0;
  long steps = 0;
  bool reached_end = false;  // stable to settings.end_time
  double energy_error = 0;   // |E(end) - E(0)| / |E(0)|
  // rms over the samples of |E_x - E_x,ref| / |E_0,ref|, and the largest pointwise one.
  double kinetic_deviation = 0, thermal_deviation = 0, potential_deviation = 0;
  double largest_deviation = 0;
  double deviation() const {
    return std::max({kinetic_deviation, thermal_deviation, potential_deviation});
  }
  double seconds = 0;
  std::vector<double> t, kinetic, thermal, potential, energy_error_curve;
};
// One SPH run of `particles` with the method to settings.end_time; `record`: into the ledger.
EvrardRun evrard_run(Context& context, const EvrardSettings& settings, const HydroMethod& method,
                     std::size_t particles, const EvrardReference& reference, bool record = true);
report::Case evrard_case(Context& context, const EvrardSettings& settings);

// Speed against accuracy (speed_accuracy.cpp).
report::Case speed_accuracy_polytrope(Context& context);
report::Case speed_accuracy_jeans(Context& context);
report::Case speed_accuracy_roche(Context& context);
report::Case speed_accuracy_gravity(Context& context);
report::Case speed_accuracy_time_steps(Context& context);

// Where methods fail (failure_studies.cpp).
report::Case failure_courant(Context& context);
report::Case failure_no_viscosity(Context& context);
report::Case failure_poly6_pressure(Context& context);
report::Case failure_global_smoothing(Context& context);
report::Case failure_barnes_hut_momentum(Context& context);

}  // namespace sphlab::validation
