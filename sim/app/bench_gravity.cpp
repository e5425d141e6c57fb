#include "sim/app/bench_gravity.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <random>

#include "common/constants.hpp"
#include "common/stopwatch.hpp"
#include "sim/gravity/gravity.hpp"
#include "sim/gravity/softening.hpp"
#include "sim/ic/distributions.hpp"
#include "sim/run/config.hpp"
#include "sim/run/driver.hpp"
#include "sim/tree/neighbours.hpp"
#include "sim/tree/octree.hpp"

namespace sphlab::app {

namespace {

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t k = values.size() / 2;
  return values.size() % 2 ? values[k] : 0.5 * (values[k - 1] + values[k]);
}

// Repeats `run` after one warm-up call until `repeats` timings, or fewer if they would take
// longer than `budget` seconds in all; returns the timings.
template <class Run>
std::vector<double> timed_repeats(Run&& run, int repeats, double budget) {
  const Stopwatch warm_clock;
  run();
  const double once = warm_clock.seconds();
  const int count = std::max(1, std::min(repeats, static_cast<int>(budget / std::max(once, 1e-9))));
  std::vector<double> timings;
  for (int r = 0; r < count; ++r) {
    const Stopwatch clock;
    run();
    timings.push_back(clock.seconds());
  }
  return timings;
}

struct GravityBenchOptions {
  std::size_t n = 100000;
  std::string method = "fmm";
  double theta = -1;  // < 0: the method's default
  bool monopole = false;
  std::string distribution = "plummer";
  double softening = 0.01;
  int leaf_size = PhysicsConfig{}.leaf_size;
  std::size_t sample = 1000;
  int repeats = 5;
  std::uint64_t seed = 1;
  bool json = false;
};

gravity::Method method_from(const GravityBenchOptions& o) {
  if (o.method == "direct") return gravity::DirectSettings{};
  if (o.method == "barnes-hut") {
    gravity::BarnesHutSettings bh;
    if (o.theta >= 0) bh.theta = o.theta;
    bh.quadrupole = !o.monopole;
    return bh;
  }
  if (o.method == "fmm") {
    gravity::FmmSettings fmm;
    if (o.theta >= 0) fmm.theta = o.theta;
    return fmm;
  }
  throw CLI::ValidationError("--method", "expected direct, barnes-hut or fmm, got " + o.method);
}

double theta_of(const gravity::Method& method) {
  if (const auto* bh = std::get_if<gravity::BarnesHutSettings>(&method)) return bh->theta;
  if (const auto* fmm = std::get_if<gravity::FmmSettings>(&method)) return fmm->theta;
  return 0;
}

void run_gravity_bench(const GravityBenchOptions& o) {
  const gravity::Method method = method_from(o);
  const Particles set = ic::distribution(o.distribution, o.n, o.seed);
  constexpr double G = 1.0;
  const std::size_t n = set.size();

  // One full evaluation from unsorted positions: tree build (sort, cells) and the force sum.
  tree::Octree tree;
  std::vector<Vec3> position(n), acceleration(n);
  std::vector<double> mass(n), potential(n);
  double build_seconds = 0, interactions = 0, cell_terms = 0, pair_terms = 0;
  gravity::Workspace workspace;
  auto evaluate = [&] {
    const Stopwatch clock;
    const bool needs_tree = !std::holds_alternative<gravity::DirectSettings>(method);
    if (needs_tree) {
      const auto order = tree.build(set.position, o.leaf_size);
      for (std::size_t k = 0; k < n; ++k) {
        position[k] = set.position[order[k]];
        mass[k] = set.mass[order[k]];
      }
    } else {
      position = set.position;
      mass = set.mass;
    }
    build_seconds = clock.seconds();
    std::fill(acceleration.begin(), acceleration.end(), Vec3::Zero());
    const gravity::GravityStats stats = gravity::self_gravity(
        method, tree, position, mass, o.softening, G, acceleration, potential, workspace);
    interactions = stats.interactions_per_particle;
    cell_terms = stats.cell_interactions / static_cast<double>(n);
    pair_terms = stats.particle_pairs / static_cast<double>(n);
  };
  std::vector<double> builds;
  const auto timings = timed_repeats([&] { evaluate(); builds.push_back(build_seconds); }, o.repeats, 30.0);
  builds.erase(builds.begin());  // the warm-up

  // Momentum: |sum m a| / sum m |a| over all particles.
  Vec3 net = Vec3::Zero();
  double scale = 0;
  for (std::size_t i = 0; i < n; ++i) {
    net += mass[i] * acceleration[i];
    scale += mass[i] * acceleration[i].norm();
  }

  // Errors against the exact softened sum on a random sample (all particles if n is small).
  std::vector<std::size_t> sample(n);
  std::iota(sample.begin(), sample.end(), 0);
  if (n > o.sample) {
    std::mt19937_64 random(o.seed + 7);
    std::shuffle(sample.begin(), sample.end(), random);
    sample.resize(o.sample);
  }
  std::vector<double> relative(sample.size());
  const double eps2 = o.softening * o.softening;
  const auto count = static_cast<std::ptrdiff_t>(sample.size());
#pragma omp parallel for schedule(dynamic, 4)
  for (std::ptrdiff_t s = 0; s < count; ++s) {
    const std::size_t i = sample[s];
    Vec3 exact = Vec3::Zero();
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const Vec3 r = position[j] - position[i];
      exact += G * mass[j] * gravity::plummer(r.squaredNorm(), eps2).inverse_cube * r;
    }
    relative[s] = (acceleration[i] - exact).norm() / exact.norm();
  }
  double sum2 = 0, worst = 0;
  for (double e : relative) {
    sum2 += e * e;
    worst = std::max(worst, e);
  }
  const double rms = std::sqrt(sum2 / static_cast<double>(relative.size()));
  const bool tree_method = o.method != "direct";
  const std::string name = o.method == "barnes-hut" && o.monopole ? "barnes-hut" : o.method;
  if (o.json) {
    fmt::print(
        "{{\"bench\": \"gravity\", \"n\": {}, \"method\": \"{}\", \"theta\": {}, \"quadrupole\": {}, "
        "\"distribution\": \"{}\", \"softening\": {}, \"threads\": {}, \"seconds\": {:.6g}, "
        "\"build_seconds\": {:.6g}, \"repeats\": {}, \"interactions_per_particle\": {:.6g}, "
        "\"cell_terms_per_particle\": {:.6g}, \"pair_terms_per_particle\": {:.6g}, "
        "\"rms_rel_error\": {:.6g}, \"max_rel_error\": {:.6g}, \"momentum_violation\": {:.6g}, "
        "\"error_sample\": {}}}\n",
        n, name, tree_method ? fmt::format("{}", theta_of(method)) : "null",
        o.method == "barnes-hut" ? (o.monopole ? "false" : "true") : (o.method == "fmm" ? "true" : "false"),
        o.distribution, o.softening, omp_get_max_threads(), median(timings),
        builds.empty() ? 0.0 : median(builds), timings.size(), interactions, cell_terms,
        pair_terms, rms, worst, net.norm() / scale, sample.size());
  } else {
    fmt::print("gravity {} n={} {}: {:.4g} s (tree build {:.3g} s), {:.1f} interactions/particle, "
               "rms error {:.3g}, max {:.3g}, momentum violation {:.3g}\n",
               name, n, o.distribution, median(timings), builds.empty() ? 0.0 : median(builds),
               interactions, rms, worst, net.norm() / scale);
  }
}

struct NeighbourBenchOptions {
  std::size_t n = 1000000;
  double neighbours = 57;
  int leaf_size = PhysicsConfig{}.leaf_size;
  int repeats = 5;
  std::uint64_t seed = 1;
  bool json = false;
};

void run_neighbour_bench(const NeighbourBenchOptions& o) {
  // Uniform points in a unit cube, one h for the requested mean number inside it.
  std::mt19937_64 random(o.seed);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::vector<Vec3> points(o.n);
  for (auto& p : points) p = Vec3(uniform(random), uniform(random), uniform(random));
  const double h = std::cbrt(3.0 * o.neighbours / (4.0 * constants::pi * o.n));
  std::vector<double> smoothing(o.n, h);
  std::vector<Vec3> sorted(o.n);
  tree::Octree tree;
  tree::NeighbourLists lists;
  double build_seconds = 0;
  std::vector<double> builds;
  auto run = [&] {
    const Stopwatch clock;
    const auto order = tree.build(points, o.leaf_size);
    for (std::size_t k = 0; k < o.n; ++k) sorted[k] = points[order[k]];
    build_seconds = clock.seconds();
    tree::find_neighbours(tree, sorted, smoothing, lists);
    builds.push_back(build_seconds);
  };
  const auto timings = timed_repeats(run, o.repeats, 30.0);
  builds.erase(builds.begin());
  const double mean = static_cast<double>(lists.total()) / static_cast<double>(o.n);
  if (o.json)
    fmt::print("{{\"bench\": \"neighbours\", \"n\": {}, \"neighbours\": {}, \"threads\": {}, "
               "\"seconds\": {:.6g}, \"build_seconds\": {:.6g}, \"repeats\": {}, "
               "\"mean_neighbours\": {:.4g}}}\n",
               o.n, o.neighbours, omp_get_max_threads(), median(timings), median(builds),
               timings.size(), mean);
  else
    fmt::print("neighbours n={}: {:.4g} s (tree build {:.3g} s), {:.1f} neighbours on average\n",
               o.n, median(timings), median(builds), mean);
}

struct MomentumBenchOptions {
  std::size_t n = 1000;
  int steps = 200;
  std::uint64_t seed = 1;
  bool json = false;
};

// The thesis's Figure 39 experiment: a cold cloud at rest (zero total momentum) collapses under
// its own gravity; the total linear momentum per unit mass is logged every step for each method.
// Barnes-Hut's asymmetric forces make it wander off zero; direct summation and the cell-cell
// method keep it at round-off.
void run_momentum_bench(const MomentumBenchOptions& o) {
  Particles cloud = ic::uniform_ball(o.n, o.seed);
  const double free_fall = std::sqrt(3 * constants::pi / 32.0 / (3.0 / (4 * constants::pi)));
  const std::vector<std::pair<std::string, gravity::Method>> methods{
      {"direct", gravity::DirectSettings{}},
      {"barnes-hut", gravity::BarnesHutSettings{0.5, false}},
      {"fmm", gravity::FmmSettings{}}};
  // Not a structured binding: the lambda below captures the name, which clang before 16 refuses.
  for (const auto& entry : methods) {
    const std::string& name = entry.first;
    const gravity::Method& method = entry.second;
    PhysicsConfig physics;
    physics.hydro.enabled = false;
    physics.gravity.G = 1.0;
    physics.gravity.softening = 0.05;
    physics.gravity.method = method;
    // 200 equal steps over half a free-fall time (t_ff of the unit ball of mass 1).
    physics.timestep.fixed_dt = 0.5 * free_fall / o.steps;
    Simulation sim(physics, cloud, {});
    sim.initialise();
    double mass = 0;
    for (double m : cloud.mass) mass += m;
    auto sample = [&](const Simulation& s, long step) {
      const Diagnostics d = s.diagnostics();
      const Vec3 velocity = d.momentum / mass;  // momentum per unit mass, as in Figure 39
      if (o.json)
        fmt::print("{{\"bench\": \"momentum\", \"method\": \"{}\", \"n\": {}, \"step\": {}, "
                   "\"time\": {:.6g}, \"momentum_per_mass\": {:.6e}, \"p_x\": {:.6e}, "
                   "\"p_y\": {:.6e}, \"p_z\": {:.6e}}}\n",
                   name, o.n, step, d.time, velocity.norm(), velocity.x(), velocity.y(), velocity.z());
      else if (step == o.steps)
        fmt::print("momentum {} n={}: |P|/M = {:.3e} after {} steps\n", name, o.n, velocity.norm(),
                   o.steps);
    };
    sample(sim, 0);
    Observer observer;
    observer.on_step = [&](Simulation& s, const StepRecord& step) {
      sample(s, step.step);
      return step.step < o.steps ? Verdict::go_on : Verdict::stop;
    };
    drive(sim, {.landing = Schedule::Landing::none},
          {.max_energy_error = std::numeric_limits<double>::infinity()}, observer);
  }
}

}  // namespace

void add_momentum_bench(CLI::App& bench) {
  auto o = std::make_shared<MomentumBenchOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "momentum", "Thesis Figure 39: total momentum per unit mass of a collapsing cloud, per step, "
                  "for direct, Barnes-Hut (theta 0.5) and fmm");
  cmd->add_option("--n", o->n, "Particles");
  cmd->add_option("--steps", o->steps, "Steps");
  cmd->add_option("--seed", o->seed, "Random seed of the cloud");
  cmd->add_flag("--json", o->json, "One JSON object per line and step");
  cmd->callback([o] { run_momentum_bench(*o); });
}

void add_gravity_bench(CLI::App& bench) {
  auto o = std::make_shared<GravityBenchOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "gravity", "Time per self-gravity evaluation (tree build included) and its error against "
                 "direct summation");
  cmd->add_option("--n", o->n, "Particles");
  cmd->add_option("--method", o->method, "direct, barnes-hut or fmm")
      ->check(CLI::IsMember({"direct", "barnes-hut", "fmm"}));
  cmd->add_option("--theta", o->theta,
                  "Opening angle (barnes-hut, default 0.5) or accuracy parameter (fmm, default 0.34)");
  cmd->add_flag("--monopole", o->monopole, "Barnes-Hut without quadrupole moments");
  cmd->add_option("--distribution", o->distribution, "plummer, uniform or impact")
      ->check(CLI::IsMember({"plummer", "uniform", "impact"}));
  cmd->add_option("--softening", o->softening, "Plummer softening (total mass 1, G = 1)");
  cmd->add_option("--leaf-size", o->leaf_size, "Particles per octree leaf");
  cmd->add_option("--sample", o->sample, "Particles checked against direct summation");
  cmd->add_option("--repeats", o->repeats, "Timed evaluations after a warm-up (median reported)");
  cmd->add_option("--seed", o->seed, "Random seed of the particle set");
  cmd->add_flag("--json", o->json, "One JSON object per line");
  cmd->callback([o] { run_gravity_bench(*o); });
}

void add_neighbour_bench(CLI::App& bench) {
  auto o = std::make_shared<NeighbourBenchOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "neighbours", "Time to build the octree and every neighbour list (r_ij <= max(h_i, h_j))");
  cmd->add_option("--n", o->n, "Particles (uniform in a cube)");
  cmd->add_option("--neighbours", o->neighbours, "Mean neighbours inside h");
  cmd->add_option("--leaf-size", o->leaf_size, "Particles per octree leaf");
  cmd->add_option("--repeats", o->repeats, "Timed runs after a warm-up (median reported)");
  cmd->add_flag("--json", o->json, "One JSON object per line");
  cmd->callback([o] { run_neighbour_bench(*o); });
}

}  // namespace sphlab::app
