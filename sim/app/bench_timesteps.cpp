#include "sim/app/bench_timesteps.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>

#include "sim/run/simulation.hpp"
#include "sim/scene/build.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/scene_error.hpp"

namespace sphlab::app {

namespace {

using Clock = std::chrono::steady_clock;

struct TimestepBenchOptions {
  std::filesystem::path scene;
  std::vector<std::string> overrides;
  double end = -1;  // scene time units after the start; < 0: see --end
  int steps = 200;
  std::filesystem::path histogram = "output/bench_timesteps/time_bins.csv";
  bool json = false;
};

struct Configuration {
  bool beeman = false;
  bool block = false;
  double max_dt = 0;  // s; 0: none
  double courant = 0.3;
};

struct Measurement {
  long steps = 0;
  double force_evaluations = 0;  // sum over steps of the particles whose forces were evaluated
  double wall_seconds = 0;
  double energy_error = 0;    // (E - E_0) / (|E_kin| + |E_int| + |E_pot|)_0, accretion counted
  double momentum_error = 0;  // |p - p0| / (sum m |v|)_0
  double end_time = 0;        // s
  bool stable = true;
};

// The particles per bin of their own step, at every synchronisation point of block runs.
class HistogramCsv {
 public:
  explicit HistogramCsv(const std::filesystem::path& path) : path_(path) {
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    file_ = std::fopen(path.c_str(), "w");
    if (!file_) throw std::runtime_error("cannot write " + path.string());
    std::fputs("courant,max_dt,time,bin,bin_dt,particles\n", file_);
  }
  ~HistogramCsv() { std::fclose(file_); }
  HistogramCsv(const HistogramCsv&) = delete;
  HistogramCsv& operator=(const HistogramCsv&) = delete;

  void write(const Configuration& c, const Simulation& sim) {
    const auto counts = sim.step_histogram();
    for (std::size_t bin = 0; bin < counts.size(); ++bin)
      if (counts[bin] > 0)
        std::fprintf(file_, "%.3g,%.6e,%.6e,%zu,%.6e,%zu\n", c.courant, c.max_dt, sim.time(), bin,
                     std::ldexp(sim.cycle_length(), -static_cast<int>(bin)), counts[bin]);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
};

double momentum_scale(const Simulation& sim) {
  double scale = 0;
  for (std::size_t i = 0; i < sim.gas().size(); ++i)
    scale += sim.gas().mass[i] * sim.gas().velocity[i].norm();
  for (const auto& p : sim.points())
    if (!p.fixed) scale += p.mass * p.velocity.norm();
  return std::max(scale, 1e-300);
}

// Runs one configuration from the shared initial state to `end` (s), or for `step_budget` steps
// if `end` is not given.
Measurement measure(const InitialState& initial, double start_time, const Configuration& c,
                    std::optional<double> end, long step_budget, HistogramCsv* histogram) {
  PhysicsConfig physics = initial.physics;
  if (c.beeman)
    physics.integrator = BeemanIntegrator{};
  else
    physics.integrator = LeapfrogIntegrator{c.block};
  physics.timestep.courant = c.courant;
  physics.timestep.max_dt = c.max_dt;
  Simulation sim(physics, initial.gas, initial.points);
  sim.set_time(start_time);
  sim.initialise(true);
  const Diagnostics first = sim.diagnostics();
  const double energy_scale = std::max(std::abs(first.kinetic_energy) + std::abs(first.internal_energy) +
                                           std::abs(first.potential_energy),
                                       1e-300);
  const double p_scale = momentum_scale(sim);
  const double first_step = sim.smallest_step();

  Measurement m;
  const auto start = Clock::now();
  const double stop = end.value_or(std::numeric_limits<double>::infinity());
  while (sim.time() < stop * (1 - 1e-12) && (end || sim.steps() < step_budget)) {
    const double cap = sim.synchronised() ? stop - sim.time() : std::numeric_limits<double>::infinity();
    sim.step(cap);
    m.force_evaluations += static_cast<double>(sim.last_active());
    if (!sim.synchronised()) continue;
    if (histogram) histogram->write(c, sim);
    const double smallest = sim.smallest_step();
    if (!std::isfinite(sim.diagnostics().conserved_energy()) || !(smallest > 1e-6 * first_step)) {
      m.stable = false;  // the runner's checks: not finite, or the time step collapsed
      break;
    }
  }
  m.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const Diagnostics last = sim.diagnostics();
  m.steps = sim.steps();
  m.end_time = sim.time();
  m.energy_error = (last.conserved_energy() - first.conserved_energy()) / energy_scale;
  m.momentum_error = (last.momentum - first.momentum).norm() / p_scale;
  return m;
}

std::string json_number(double value) {
  return std::isfinite(value) ? fmt::format("{:.6g}", value) : "null";
}

void run_timestep_bench(const TimestepBenchOptions& o) {
  Scene scene;
  try {
    scene = load_scene(o.scene, o.overrides);
  } catch (const SceneError& error) {
    throw CLI::ValidationError("--scene", error.what());
  }
  const auto log = [&](const std::string& line) {
    if (!o.json) fmt::print(stderr, "  {}\n", line);
  };
  const InitialState initial = build_initial_state(scene, log);
  const double courant = scene.physics.timestep.courant;
  const std::size_t n = initial.gas.size();

  // The reference, global leapfrog at the scene's Courant number, also fixes the end time.
  std::optional<double> end;
  if (o.end >= 0) end = scene.start_time + o.end * scene.units.time;
  double first_step = 0;
  {
    PhysicsConfig physics = initial.physics;
    physics.integrator = LeapfrogIntegrator{false};
    Simulation probe(physics, initial.gas, initial.points);
    probe.initialise(true);
    first_step = probe.smallest_step();
  }

  HistogramCsv histogram(o.histogram);
  std::vector<std::pair<Configuration, Measurement>> rows;
  auto report = [&](const Configuration& c, const Measurement& m) {
    rows.emplace_back(c, m);
    // Block rows against global leapfrog at the same Courant number.
    const Measurement* global = nullptr;
    for (const auto& [rc, rm] : rows)
      if (!rc.beeman && !rc.block && rc.courant == c.courant) global = &rm;
    const bool compare = c.block && global;
    const double saving = compare ? global->force_evaluations / m.force_evaluations : NAN;
    const double energy_ratio =
        compare ? std::abs(m.energy_error) / std::abs(global->energy_error) : NAN;
    if (o.json)
      fmt::print("{{\"bench\": \"timesteps\", \"scene\": \"{}\", \"n\": {}, \"threads\": {}, "
                 "\"integrator\": \"{}\", \"block\": {}, \"max_dt\": {}, \"courant\": {}, "
                 "\"end_time\": {:.6g}, \"steps\": {}, \"force_evaluations\": {:.0f}, "
                 "\"wall_seconds\": {:.4g}, \"energy_error\": {:.6g}, \"momentum_error\": {:.6g}, "
                 "\"saving_vs_global\": {}, \"energy_error_vs_global\": {}, \"stable\": {}}}\n",
                 scene.file.stem().string(), n, omp_get_max_threads(),
                 c.beeman ? "beeman" : "leapfrog", c.block, c.max_dt > 0 ? json_number(c.max_dt) : "null",
                 c.courant, m.end_time, m.steps, m.force_evaluations, m.wall_seconds,
                 m.energy_error, m.momentum_error, json_number(saving), json_number(energy_ratio),
                 m.stable);
    else
      fmt::print("{:8} {:6} C0={:<5.3g} max_dt={:<9.3g} {:6} steps {:12.0f} force evaluations "
                 "{:8.1f} s  energy {:+.2e}  momentum {:.2e}{}\n",
                 c.beeman ? "beeman" : "leapfrog", c.block ? "block" : "global", c.courant,
                 c.max_dt, m.steps, m.force_evaluations, m.wall_seconds, m.energy_error,
                 m.momentum_error,
                 compare ? fmt::format("  ({:.1f}x fewer evaluations, energy error {:.2f}x)",
                                       saving, energy_ratio)
                         : "");
    std::fflush(stdout);
  };

  const Configuration reference{false, false, 0, courant};
  const Measurement reference_run =
      measure(initial, scene.start_time, reference, end, o.steps, nullptr);
  if (!end) end = reference_run.end_time;
  report(reference, reference_run);
  report({true, false, 0, courant}, measure(initial, scene.start_time, {true, false, 0, courant}, end, 0, nullptr));
  const Configuration half{false, false, 0, courant / 2};
  report(half, measure(initial, scene.start_time, half, end, 0, nullptr));
  // Block steps: the longest bin 16, 64 and 256 times the smallest step at the start (the
  // global step), at both Courant numbers.
  for (const double c0 : {courant, courant / 2})
    for (const double factor : {16.0, 64.0, 256.0}) {
      const Configuration block{false, true, factor * first_step * c0 / courant, c0};
      report(block, measure(initial, scene.start_time, block, end, 0, &histogram));
    }
  if (!o.json) fmt::print("time-bin histogram: {}\n", histogram.path().string());
}

}  // namespace

void add_timestep_bench(CLI::App& bench) {
  auto o = std::make_shared<TimestepBenchOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "timesteps",
      "Particle-force evaluations, wall time and energy and momentum errors of global Beeman, "
      "global leapfrog and block leapfrog (several max steps and Courant numbers) on a scene, "
      "to the same end time; particles per time bin as CSV");
  cmd->add_option("--scene", o->scene, "Scene file (TOML)")->required();
  cmd->add_option("--set", o->overrides, "Override a scene key, as for `sphlab run`")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--end", o->end,
                  "Simulated time after the scene's start, in its time unit (default: what global "
                  "leapfrog reaches in --steps steps)");
  cmd->add_option("--steps", o->steps, "Steps of the global-leapfrog reference without --end");
  cmd->add_option("--histogram", o->histogram, "CSV of particles per time bin (block runs)");
  cmd->add_flag("--json", o->json, "One JSON object per line and configuration");
  cmd->callback([o] { run_timestep_bench(*o); });
}

}  // namespace sphlab::app
