#pragma once

// What the cases of one validation run share: the options, the conservation ledger that the
// conservation case reports, and the relaxed stars that several cases start from.
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "sim/core/particles.hpp"
#include "sim/run/config.hpp"
#include "validate/cases/options.hpp"

namespace sphlab::validation {

// Conservation errors of one simulation run, with bounds that depend on its methods
// (conservation.hpp), recorded by the case that ran it.
struct ConservationRecord {
  std::string case_name, run;  // e.g. "polytrope_equilibrium", "n1_N1000" (an identifier)
  std::string description;     // e.g. "n = 1, N = 1000, held for 20 t_dyn"
  std::string methods;         // e.g. "fmm (theta 0.34), poly6/spiky, Beeman C = 0.3"
  long steps = 0;
  // Relative errors, as sim/run/diagnostics.hpp's conservation_errors defines them.
  double energy_error = 0, momentum_error = 0, angular_momentum_error = 0;
  double energy_bound = 0, momentum_bound = 0, angular_momentum_bound = 0;
  std::string energy_reason, momentum_reason, angular_momentum_reason;
  // false in a periodic box, which has no rotational symmetry: no angular momentum check.
  bool angular_momentum_conserved = true;
};

// A star built by ic::lattice_sphere with a Lane-Emden profile and relaxed by ic::relax_body,
// in G = M = R = 1 units.
struct RelaxedStar {
  Particles particles;  // at rest, centred on the origin
  PhysicsConfig physics;  // what it was relaxed with (and is run with)
  double dynamical_times = 0;  // relaxation time used, in t_dyn
  long steps = 0;
  double kinetic_ratio = 0;
  bool converged = false;
  double seconds = 0;  // wall time of the build
};

struct StarRecipe {
  double index = 1;  // polytropic index n
  std::size_t particles = 1000;
  kernels::KernelSelection kernels;
  bool operator<(const StarRecipe& o) const {
    return std::tie(index, particles, kernels.density, kernels.gradient) <
           std::tie(o.index, o.particles, o.kernels.density, o.kernels.gradient);
  }
};

class Context {
 public:
  explicit Context(Options options) : options_(options) {}

  const Options& options() const { return options_; }
  bool quick() const { return options_.tier == Tier::quick; }
  Fault fault() const { return options_.fault; }

  void record(ConservationRecord record) { ledger_.push_back(std::move(record)); }
  const std::vector<ConservationRecord>& ledger() const { return ledger_; }

  // The relaxed star for the recipe, built on first use (stars.hpp) and kept for the run.
  const RelaxedStar& relaxed_star(const StarRecipe& recipe);

 private:
  Options options_;
  std::vector<ConservationRecord> ledger_;
  std::map<StarRecipe, std::unique_ptr<RelaxedStar>> stars_;
};

}  // namespace sphlab::validation
