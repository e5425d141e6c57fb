#include "sim/app/bench_step.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "common/stopwatch.hpp"
#include "sim/app/frame_view.hpp"
#include "sim/run/driver.hpp"
#include "sim/scene/build.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/scene_error.hpp"

namespace sphlab::app {

namespace {

struct StepBenchOptions {
  std::filesystem::path scene;
  std::vector<std::string> overrides;
  int steps = 50;
  std::size_t particles = 0;  // 0: the scene's
  bool json = false;
};

// The process's resident memory now and at its peak (bytes).
std::size_t resident_bytes() {
  long pages_total = 0, pages_resident = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages_total, &pages_resident) != 2) pages_resident = 0;
    std::fclose(f);
  }
  return static_cast<std::size_t>(pages_resident) * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}
std::size_t peak_resident_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<std::size_t>(usage.ru_maxrss) * 1024;  // Linux reports kilobytes
}

void run_step_bench(const StepBenchOptions& o) {
  const std::size_t rss_at_start = resident_bytes();
  std::vector<std::string> overrides = o.overrides;
  if (o.particles > 0) overrides.push_back(fmt::format("resolution.particles={}", o.particles));
  Scene scene;
  try {
    scene = load_scene(o.scene, overrides);
  } catch (const SceneError& error) {
    throw CLI::ValidationError("--scene", error.what());
  }
  const auto log = [&](const std::string& line) {
    if (!o.json) fmt::print(stderr, "  {}\n", line);
  };
  const Stopwatch setup_clock;
  InitialState initial = build_initial_state(scene, log);
  Simulation sim(initial.physics, std::move(initial.gas), std::move(initial.points));
  initial = {};
  sim.set_time(scene.start_time);
  sim.initialise(true);
  const double setup_seconds = setup_clock.seconds();
  const std::size_t n = sim.gas().size();

  // The run's own schedule and output work (its frame views and diagnostics rows), minus the
  // renderer and encoder, which run on their own thread in `sphlab run`.
  FrameViews views(scene);
  views.settings(sim);  // fixes the colour ranges from the first state, as a run does
  double output_seconds = 0;
  Observer observer;
  observer.on_step = [&](Simulation& s, const StepRecord&) {
    return s.steps() < o.steps ? Verdict::go_on : Verdict::stop;
  };
  observer.on_output = [&](Simulation& s, int, const Diagnostics& d) {
    const Stopwatch clock;
    const render::FrameView view = views.view(s);
    const std::string row = fmt::format("{:.9e},{:.9e},{}\n", d.time, d.total_energy(), view.size());
    output_seconds += clock.seconds();
    return Verdict::go_on;
  };
  sim.reset_phase_times();
  const long steps_before = sim.steps();
  const DriveOutcome outcome = drive(sim,
                                     {.start = scene.start_time,
                                      .interval = scene.output_interval,
                                      .end = scene.end_time,
                                      .landing = Schedule::Landing::outputs},
                                     {.max_energy_error = std::numeric_limits<double>::infinity()},
                                     observer);
  const long steps = sim.steps() - steps_before;
  const double seconds = outcome.wall_seconds;
  const PhaseTimes& phases = sim.phase_times();
  // What neither the step's phases nor the outputs hold: the driver's per-step health checks
  // (a diagnostics() sum over the particles) and its choice of the next step.
  const double driver_seconds = std::max(0.0, seconds - phases.total() - output_seconds);
  const double updates_per_second = outcome.particle_steps / seconds;
  const std::size_t peak = peak_resident_bytes();
  const double bytes_per_particle =
      static_cast<double>(peak - std::min(peak, rss_at_start)) / static_cast<double>(std::max<std::size_t>(n, 1));

  struct Row {
    std::string_view name;
    double seconds;
  };
  std::vector<Row> rows;
  for (std::size_t k = 0; k < phase_names.size(); ++k)
    rows.push_back({phase_names[k], phases.seconds(static_cast<Phase>(k))});
  rows.push_back({"output", output_seconds});
  rows.push_back({"driver", driver_seconds});

  const std::string name = scene.file.stem().string();
  if (o.json) {
    std::string phase_json, share_json;
    for (const Row& row : rows) {
      phase_json += fmt::format("{}\"{}\": {:.6g}", phase_json.empty() ? "" : ", ", row.name, row.seconds);
      share_json += fmt::format("{}\"{}\": {:.4f}", share_json.empty() ? "" : ", ", row.name,
                                row.seconds / seconds);
    }
    fmt::print("{{\"bench\": \"step\", \"scene\": \"{}\", \"n\": {}, \"threads\": {}, \"steps\": {}, "
               "\"particle_steps\": {:.0f}, \"seconds\": {:.6g}, \"updates_per_second\": {:.6g}, "
               "\"setup_seconds\": {:.4g}, \"peak_rss_bytes\": {}, \"bytes_per_particle\": {:.1f}, "
               "\"phases\": {{{}}}, \"shares\": {{{}}}}}\n",
               name, n, omp_get_max_threads(), steps, outcome.particle_steps, seconds,
               updates_per_second, setup_seconds, peak, bytes_per_particle, phase_json, share_json);
  } else {
    fmt::print("bench step {}: {} particles, {} threads, {} steps in {:.3f} s (set-up {:.1f} s): "
               "{:.3g} particle-updates/s; peak RSS {:.1f} MB, {:.0f} bytes per particle\n",
               name, n, omp_get_max_threads(), steps, seconds, setup_seconds, updates_per_second,
               peak / 1e6, bytes_per_particle);
    for (const Row& row : rows)
      fmt::print("  {:<13} {:9.4f} s  {:5.1f} %\n", row.name, row.seconds, 100 * row.seconds / seconds);
  }
  std::fflush(stdout);
}

}  // namespace

void add_step_bench(CLI::App& bench) {
  auto o = std::make_shared<StepBenchOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "step", "Wall seconds and share of each phase of a scene's step (tree, neighbours, density, "
              "EOS, hydro forces, gravity, integration, sinks, outputs), particle-updates per "
              "second, peak memory");
  cmd->add_option("--scene", o->scene, "Scene file (TOML)")->required();
  cmd->add_option("--set", o->overrides, "Override a scene key, as for `sphlab run`")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--steps", o->steps, "Steps to time after the set-up")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--particles", o->particles, "Particles (resolution.particles; default the scene's)");
  cmd->add_flag("--json", o->json, "One JSON object");
  cmd->callback([o] { run_step_bench(*o); });
}

}  // namespace sphlab::app
