#include "sim/app/bench_timesteps.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "sim/run/driver.hpp"
#include "sim/scene/build.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/scene_error.hpp"

namespace sphlab::app {

namespace {


struct TimestepBenchOptions {
  std::filesystem::path scene;
  std::vector<std::string> overrides;
  double end = -1;  // scene time units after the start; < 0: what the reference reaches in `steps`
  int steps = 700;
  std::filesystem::path out;  // default output/bench_timesteps/<scene>/
  bool json = false;
  bool chart = true;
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
  // Relative errors as sim/run/diagnostics.hpp's conservation_errors defines them.
  double energy_error = 0, momentum_error = 0, angular_momentum_error = 0;
  double end_time = 0;                // s
  bool stable = true;
};

// A plain CSV file written as the bench goes (a partial bench keeps what it measured).
class CsvFile {
 public:
  CsvFile(const std::filesystem::path& path, const char* header) : path_(path) {
    file_ = std::fopen(path.c_str(), "w");
    if (!file_) throw std::runtime_error("cannot write " + path.string());
    std::fputs(header, file_);
  }
  ~CsvFile() { std::fclose(file_); }
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;
  void line(const std::string& text) {
    std::fputs(text.c_str(), file_);
    std::fflush(file_);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
};

// Thesis Figure 14: how many particles have each safe step size (their own, eq. 56, 58, 59, before
// any binning), in octaves of seconds [2^k, 2^(k+1)), at each synchronisation, and how many of
// them have it set by each limit (what physics makes the short steps short). `ideal_saving`, the
// same on every row of a time: N / sum_i (dt_min / dt_i), how many times fewer evaluations
// individual steps would need if every particle took exactly its own safe step (no power-of-two
// rounding, no limiter) - the most any individual-step scheme can save at that moment.
void write_step_histogram(CsvFile& csv, const Simulation& sim) {
  struct Octave {
    int exponent = 0;
    std::size_t particles = 0, cfl = 0, force = 0, velocity = 0;
  };
  std::vector<Octave> octaves;  // few entries
  const auto& steps = sim.gas().time_step;
  if (steps.empty()) return;
  const double dt_min = *std::min_element(steps.begin(), steps.end());
  double relative_rate = 0;  // sum_i dt_min / dt_i
  for (const double dt : steps) relative_rate += dt_min / dt;
  const double ideal_saving = static_cast<double>(steps.size()) / relative_rate;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    int exponent = 0;
    std::frexp(steps[i], &exponent);
    auto it = std::find_if(octaves.begin(), octaves.end(),
                           [&](const Octave& o) { return o.exponent == exponent; });
    if (it == octaves.end()) it = octaves.insert(octaves.end(), Octave{exponent});
    ++it->particles;
    const timestep::StepLimits limits = sim.step_limits(i);
    const double smallest = limits.smallest();
    if (limits.cfl == smallest)
      ++it->cfl;
    else if (limits.force == smallest)
      ++it->force;
    else
      ++it->velocity;
  }
  std::sort(octaves.begin(), octaves.end(),
            [](const Octave& a, const Octave& b) { return a.exponent < b.exponent; });
  for (const Octave& o : octaves)
    csv.line(fmt::format("{:.6e},{:.6e},{},{},{},{},{:.4f}\n", sim.time(),
                         std::ldexp(1.0, o.exponent - 1), o.particles, o.cfl, o.force, o.velocity,
                         ideal_saving));
}

// Runs one configuration from the shared initial state to `end` (s), or for `step_budget` steps
// if `end` is not given. Only synchronised states are compared (block runs end on a cycle).
Measurement measure(const InitialState& initial, double start_time, const Configuration& c,
                    std::optional<double> end, long step_budget, CsvFile* histogram) {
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
  if (histogram) write_step_histogram(*histogram, sim);

  Measurement m;
  // Either to `end`, landing on it, or for the step budget; a collapsed step or a state gone
  // non-finite ends a configuration as unstable, as in `sphlab run`, but no energy bound does
  // (the bench measures the error).
  const Schedule schedule =
      end ? Schedule{.start = start_time, .end = *end, .landing = Schedule::Landing::outputs_and_end}
          : Schedule{.start = start_time, .landing = Schedule::Landing::none};
  Observer observer;
  observer.on_step = [&](Simulation& s, const StepRecord& step) {
    if (histogram && step.synchronised) write_step_histogram(*histogram, s);
    return end || s.steps() < step_budget ? Verdict::go_on : Verdict::stop;
  };
  const DriveOutcome outcome = drive(
      sim, schedule, {.max_energy_error = std::numeric_limits<double>::infinity()}, observer);
  m.force_evaluations = outcome.particle_steps;
  m.wall_seconds = outcome.wall_seconds;
  m.stable = outcome.stable();
  m.steps = sim.steps();
  m.end_time = sim.time();
  const ConservationErrors errors = conservation_errors(outcome.first, sim.diagnostics());
  m.energy_error = errors.energy;
  m.momentum_error = errors.momentum;
  m.angular_momentum_error = errors.angular_momentum;
  return m;
}

std::string json_number(double value) {
  return std::isfinite(value) ? fmt::format("{:.6g}", value) : "null";
}

// The charts (sim/timestep/make_charts.py, matplotlib): a missing Python or matplotlib costs only
// the pictures, which the CSVs can give later.
void draw_charts(const std::filesystem::path& folder, bool quiet) {
  const std::filesystem::path script =
      std::filesystem::path(SPHLAB_SOURCE_DIR) / "sim" / "timestep" / "make_charts.py";
  const std::string command = fmt::format("/usr/bin/python3 '{}' '{}'{}", script.string(),
                                          folder.string(), quiet ? " >/dev/null 2>&1" : " 1>&2");
  if (std::system(command.c_str()) != 0)
    fmt::print(stderr, "sphlab: no charts (needs /usr/bin/python3 with matplotlib): run {}\n",
               command);
}

void run_timestep_bench(const TimestepBenchOptions& o) {
  Scene scene;
  try {
    scene = load_scene(o.scene, o.overrides);
  } catch (const SceneError& error) {
    throw CLI::ValidationError("--scene", error.what());
  }
  const std::string name = scene.file.stem().string();
  const std::filesystem::path folder =
      o.out.empty() ? std::filesystem::path("output") / "bench_timesteps" / name : o.out;
  std::filesystem::create_directories(folder);
  const auto log = [&](const std::string& line) { fmt::print(stderr, "  {}\n", line); };
  const InitialState initial = build_initial_state(scene, log);
  const double courant = scene.physics.timestep.courant;
  const std::size_t n = initial.gas.size();

  std::optional<double> end;
  if (o.end >= 0) end = scene.start_time + o.end * scene.units.time;
  double first_step = 0;  // the global leapfrog step at the start
  {
    PhysicsConfig physics = initial.physics;
    physics.integrator = LeapfrogIntegrator{false};
    Simulation probe(physics, initial.gas, initial.points);
    probe.initialise(true);
    first_step = probe.smallest_step();
  }

  CsvFile table(folder / "timesteps.csv",
                "scene,particles,threads,integrator,block,max_dt,courant,end_time,steps,"
                "force_evaluations,wall_seconds,energy_error,momentum_error,"
                "angular_momentum_error,saving_vs_global,energy_error_vs_global,stable\n");
  CsvFile histogram(folder / "time_bins.csv",
                    "time,step_from,particles,set_by_cfl,set_by_force,set_by_velocity,"
                    "ideal_saving\n");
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
    const char* integrator = c.beeman ? "beeman" : "leapfrog";
    const std::string max_dt = c.max_dt > 0 ? json_number(c.max_dt) : "null";
    table.line(fmt::format("{},{},{},{},{},{},{},{:.6g},{},{:.0f},{:.4g},{:.6g},{:.6g},{:.6g},{},{},{}\n",
                           name, n, omp_get_max_threads(), integrator, c.block,
                           c.max_dt > 0 ? max_dt : "", c.courant, m.end_time, m.steps,
                           m.force_evaluations, m.wall_seconds, m.energy_error, m.momentum_error,
                           m.angular_momentum_error, compare ? json_number(saving) : "",
                           compare ? json_number(energy_ratio) : "", m.stable));
    if (o.json)
      fmt::print("{{\"bench\": \"timesteps\", \"scene\": \"{}\", \"n\": {}, \"threads\": {}, "
                 "\"integrator\": \"{}\", \"block\": {}, \"max_dt\": {}, \"courant\": {}, "
                 "\"end_time\": {:.6g}, \"steps\": {}, \"force_evaluations\": {:.0f}, "
                 "\"wall_seconds\": {:.4g}, \"energy_error\": {:.6g}, \"momentum_error\": {:.6g}, "
                 "\"angular_momentum_error\": {:.6g}, \"saving_vs_global\": {}, "
                 "\"energy_error_vs_global\": {}, \"stable\": {}}}\n",
                 name, n, omp_get_max_threads(), integrator, c.block, max_dt, c.courant,
                 m.end_time, m.steps, m.force_evaluations, m.wall_seconds, m.energy_error,
                 m.momentum_error, m.angular_momentum_error, json_number(saving),
                 json_number(energy_ratio), m.stable);
    else
      fmt::print("{:8} {:6} C0={:<5.3g} max_dt={:<9} {:6} steps {:12.0f} force evaluations "
                 "{:8.1f} s  energy {:+.2e}  momentum {:.2e}{}\n",
                 integrator, c.block ? "block" : "global", c.courant,
                 c.max_dt > 0 ? fmt::format("{:.3g}", c.max_dt) : "none", m.steps,
                 m.force_evaluations, m.wall_seconds, m.energy_error, m.momentum_error,
                 compare ? fmt::format("  ({:.2f}x fewer evaluations, energy error {:.2f}x)",
                                       saving, energy_ratio)
                         : "");
    std::fflush(stdout);
  };

  // The reference, global leapfrog at the scene's Courant number, also fixes the end time.
  const Configuration reference{false, false, 0, courant};
  const Measurement reference_run =
      measure(initial, scene.start_time, reference, end, o.steps, nullptr);
  if (!end) end = reference_run.end_time;
  fmt::print(stderr,
             "sphlab: bench timesteps on {} ({} particles, {} threads): every configuration runs "
             "from t = {:.6g} to {:.6g} {} ({}); the first global step is {:.3g} s\n",
             name, n, omp_get_max_threads(), scene.start_time / scene.units.time,
             *end / scene.units.time, scene.units.time_name,
             o.end >= 0 ? "--end" : fmt::format("what global leapfrog reaches in --steps {}", o.steps),
             first_step);
  report(reference, reference_run);
  auto run = [&](const Configuration& c, CsvFile* bins) {
    report(c, measure(initial, scene.start_time, c, end, 0, bins));
  };
  run({true, false, 0, courant}, nullptr);
  // Block steps: the cycle chosen by the particles, then the thesis's user-defined largest step
  // at 8 and 2 times the first global step (bins fixed in advance: each step rounded down).
  run({false, true, 0, courant}, &histogram);
  run({false, true, 8 * first_step, courant}, nullptr);
  run({false, true, 2 * first_step, courant}, nullptr);
  run({false, false, 0, courant / 2}, nullptr);
  run({false, true, 0, courant / 2}, nullptr);
  fmt::print(stderr, "sphlab: wrote {} and {}\n", table.path().string(), histogram.path().string());
  if (o.chart) draw_charts(folder, o.json);
}

}  // namespace

void add_timestep_bench(CLI::App& bench) {
  auto o = std::make_shared<TimestepBenchOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "timesteps",
      "Particle-force evaluations, wall time and energy and momentum errors of global Beeman, "
      "global leapfrog and block leapfrog (several max steps and Courant numbers) on a scene, "
      "to the same end time; writes timesteps.csv, time_bins.csv and their charts");
  cmd->add_option("--scene", o->scene, "Scene file (TOML)")->required();
  cmd->add_option("--set", o->overrides, "Override a scene key, as for `sphlab run`")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--end", o->end,
                  "Simulated time after the scene's start, in its time unit (default: what global "
                  "leapfrog at the scene's Courant number reaches in --steps steps)");
  cmd->add_option("--steps", o->steps, "Steps of the global-leapfrog reference without --end")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--out", o->out, "Folder for the CSVs and charts (default output/bench_timesteps/<scene>/)");
  cmd->add_flag("--json", o->json, "One JSON object per line and configuration");
  cmd->add_flag("!--no-chart", o->chart, "Skip the matplotlib charts");
  cmd->callback([o] { run_timestep_bench(*o); });
}

}  // namespace sphlab::app
