#include "sim/app/run_command.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "common/stopwatch.hpp"
#include "common/text.hpp"
#include "render/movie_pipeline.hpp"
#include "sim/analytic/jeans.hpp"
#include "sim/app/frame_view.hpp"
#include "sim/app/progress_display.hpp"
#include "sim/app/run_folder.hpp"
#include "sim/app/run_limits.hpp"
#include "sim/io/frame_data_series.hpp"
#include "sim/io/snapshot_series.hpp"
#include "sim/run/diagnostics_csv.hpp"
#include "sim/run/driver.hpp"
#include "sim/run/step_log.hpp"
#include "sim/scene/build.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/scene_error.hpp"

namespace sphlab::app {

namespace {

// M / M_J for every gas cloud (a gas body not relaxed to equilibrium) at the start: the thesis's eq. (63) and the virial form (2K + W = 0
// for a uniform isothermal sphere), with the isothermal sound speed c_s^2 = P / rho at the
// body's mean SPH density. Above 1, gravity wins and the body collapses.
void report_jeans_ratios(const Scene& scene, const Simulation& sim, ProgressDisplay& display) {
  const Particles& gas = sim.gas();
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const BodySpec& spec = scene.bodies[b];
    if (spec.kind != BodySpec::Kind::gas || spec.relax) continue;  // clouds, not bodies in equilibrium
    double pressure = 0, density = 0, count = 0;
    for (std::size_t i = 0; i < gas.size(); ++i)
      if (gas.body[i] == b) {
        pressure += gas.pressure[i];
        density += gas.density[i];
        count += 1;
      }
    if (count == 0 || pressure <= 0) continue;
    const analytic::IsothermalGas gas_state = analytic::IsothermalGas::from_sound_speed(std::sqrt(pressure / density));
    const double rho = spec.mass / (4.0 / 3.0 * constants::pi * std::pow(spec.radius, 3));
    const double G = sim.config().gravity.G;
    display.message(fmt::format("  {}: M/M_J = {:.2f} (thesis eq. 63), {:.2f} (virial form)", spec.name,
                                spec.mass / analytic::jeans_mass_thesis(gas_state, rho, G),
                                spec.mass / analytic::jeans_mass_virial(gas_state, rho, G)));
  }
}

// How often the progress line is refreshed (wall seconds): a terminal redraws it in place.
constexpr double progress_refresh_seconds = 0.25;

}  // namespace

int run_command(const RunOptions& options) {
  Scene scene;
  try {
    scene = load_scene(options.scene, options.overrides);
  } catch (const SceneError& error) {
    fmt::print(stderr, "sphlab: error: {}\n", error.what());
    return 2;
  }
  const double neighbours =
      scene.physics.hydro.enabled ? scene.physics.hydro.smoothing.target_neighbours : 0;
  const std::string problem = memory_problem(scene.particles, neighbours, omp_get_max_threads());
  if (!problem.empty()) {
    fmt::print(stderr, "sphlab: error: {}: resolution.particles = {}: {}\n",
               elide(scene.file.string(), 200), scene.particles, problem);
    return 2;
  }
  // Held until the run returns: no other run writes here meanwhile (declared first, so released
  // after every output below is finished or removed).
  std::optional<RunFolder> owned;
  try {
    owned.emplace(options.out.value_or(std::filesystem::path("output") / scene.file.stem()));
  } catch (const FolderError& error) {
    fmt::print(stderr, "sphlab: error: {}\n", error.what());
    return 2;
  }
  const std::filesystem::path& folder = owned->path();
  const std::string stem = scene.file.stem().string();

  ProgressDisplay display(scene.units);
  display.message(fmt::format("sphlab: {} — {} particles, {} threads", elide(scene.title),
                              scene.particles, omp_get_max_threads()));
  const Stopwatch setup_clock;
  InitialState initial;
  try {
    initial =
        build_initial_state(scene, [&](const std::string& line) { display.message("  " + line); });
  } catch (const UnstableSetup& error) {
    fmt::print(stderr, "sphlab: the set-up is unstable: {}\n", error.what());
    return 3;
  }
  Simulation sim(initial.physics, std::move(initial.gas), std::move(initial.points));
  sim.set_time(scene.start_time);
  const int sweeps = sim.initialise(true);
  const Diagnostics start = sim.diagnostics();
  display.message(fmt::format(
      "  smoothing lengths relaxed in {} sweeps: {:.1f} neighbours on average (target {}); "
      "softening {:.3g} {}; set-up {:.1f} s",
      sweeps, start.mean_neighbours, scene.physics.hydro.smoothing.target_neighbours,
      initial.physics.gravity.softening / scene.units.length, scene.units.length_name,
      setup_clock.seconds()));

  report_jeans_ratios(scene, sim, display);

  FrameViews views(scene);
  render::MovieSettings movie;
  movie.render = views.settings(sim);
  movie.video.width = movie.render.width;
  movie.video.height = movie.render.height;
  movie.video.fps = scene.fps;
  movie.video.output = folder / (stem + ".mp4");
  if (options.frames || scene.render.write_frames) movie.frame_folder = folder / "frames";
  render::MoviePipeline pipeline(movie);
  DiagnosticsCsv csv(folder / "diagnostics.csv");
  StepLog step_log(folder / "steps.log");
  io::SnapshotSeries snapshots(scene, sim, folder);
  io::FrameDataSeries frame_data(folder, scene.frame_data,
                                 {scene.file.string(), scene.resolved_toml, scene.fps, movie.render});

  const Schedule schedule{.start = sim.time(),
                          .interval = scene.output_interval,
                          .end = scene.end_time,
                          .landing = Schedule::Landing::outputs};
  const HealthLimits limits{.max_energy_error = scene.max_energy_error};
  const Stopwatch run_clock;
  Progress progress{.end_time = scene.end_time};
  double last_report = -1;
  auto report = [&](const Simulation& s, bool finished) {
    progress.time = s.time();
    progress.steps = s.steps();
    progress.particles = s.gas().size();
    progress.wall_seconds = run_clock.seconds();
    progress.finished = finished;
    const double done = (s.time() - schedule.start) / (scene.end_time - schedule.start);
    progress.eta_seconds = finished ? 0 : done > 0.01 ? progress.wall_seconds * (1 - done) / done : -1;
    display.update(progress);
  };
  Observer observer;
  observer.on_step = [&](Simulation& s, const StepRecord& step) {
    step_log.write(step);
    if (const double wall = run_clock.seconds(); wall - last_report >= progress_refresh_seconds) {
      last_report = wall;
      report(s, false);
    }
    return Verdict::go_on;
  };
  observer.on_output = [&](Simulation& s, int output, const Diagnostics& d) {
    csv.write(d, s.steps(), s.gas().size());
    io::FrameRecord frame = views.record(s);
    if (frame_data.enabled()) frame_data.submit(frame);
    pipeline.submit(std::move(frame.view));
    snapshots.on_output(s, output);
    ++progress.outputs;
    return Verdict::go_on;
  };
  const DriveOutcome outcome = drive(sim, schedule, limits, observer);
  // The final state, unless the run went unstable: that state cannot be trusted.
  if (outcome.stable()) snapshots.on_output(sim, outcome.outputs - 1, true);
  if (snapshots.written() > 0)
    display.message(fmt::format("  {} snapshots in {}: {:.1f} MB, {:.2f} s writing",
                                snapshots.written(), snapshots.folder().string(),
                                snapshots.bytes() / 1e6, snapshots.seconds()));
  frame_data.finish();
  if (frame_data.written() > 0)
    display.message(fmt::format(
        "  {} frames of frame data in {}: {:.1f} MB ({:.1f} bytes per particle per frame), "
        "{:.2f} s writing beside the run ({:.2f} s of CPU)",
        frame_data.written(), frame_data.folder().string(), frame_data.bytes() / 1e6,
        frame_data.bytes() / std::max<double>(frame_data.particle_frames(), 1),
        frame_data.seconds(), frame_data.cpu_seconds()));
  report(sim, true);
  display.finish();
  pipeline.finish();
  csv.commit();
  step_log.commit();

  const render::PipelineStats video = pipeline.stats();
  const ConservationErrors errors = conservation_errors(outcome.first, outcome.last);
  fmt::print(
      "sphlab: wrote {} ({} frames, {:.1f} s at {} fps), {} and steps.log\n"
      "  {} steps, {:.3g} particle-force evaluations/s on {} threads, run {:.1f} s\n"
      "  render {:.1f} frames/s, encode {:.1f} frames/s, simulation waited {:.2f} s for the "
      "encoder\n"
      "  energy error |E - E0| / (|E_kin| + |E_int| + |E_pot|)_0 = {:.2e} (accretion counted); "
      "momentum change |p - p0| / sqrt(2 M E_s) = {:.2e}; angular momentum change "
      "|L - L0| / max(sqrt(2 E_s sum m x^2), |L0|) = {:.2e}\n",
      movie.video.output.string(), video.frames_done, video.frames_done / double(scene.fps),
      scene.fps, (folder / "diagnostics.csv").string(), outcome.steps,
      outcome.particle_steps / std::max(outcome.wall_seconds, 1e-9), omp_get_max_threads(),
      outcome.wall_seconds, video.frames_done / std::max(video.render_seconds, 1e-9),
      video.frames_done / std::max(video.encode_seconds, 1e-9), video.submit_blocked_seconds,
      errors.energy, errors.momentum, errors.angular_momentum);
  if (sim.accreted_particles() > 0) {
    const Simulation::AccretionBalance balance = sim.accretion_balance();
    fmt::print("  sinks: {} formed, {} gas particles accreted; the merges changed total mass by "
               "{:.1e} and linear momentum by {:.1e} (relative, largest single step)\n",
               sim.sinks_formed(), sim.accreted_particles(), balance.mass, balance.momentum);
  }
  if (!outcome.stable()) {
    fmt::print(stderr, "sphlab: the run went unstable and stopped: {}\n", outcome.diagnosis);
    fmt::print(stderr, "sphlab: kept the movie and diagnostics up to the last good output\n");
    return 3;
  }
  return 0;
}

}  // namespace sphlab::app
