#include "sim/app/run_command.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "common/stopwatch.hpp"
#include "common/text.hpp"
#include "render/media.hpp"
#include "sim/analytic/jeans.hpp"
#include "sim/app/frame_view.hpp"
#include "sim/app/progress_display.hpp"
#include "sim/app/run_folder.hpp"
#include "sim/app/resume.hpp"
#include "sim/app/run_limits.hpp"
#include "sim/app/stop_signals.hpp"
#include "sim/app/wait_policy.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/io/frame_data.hpp"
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


// Submits the stored frames 0 .. count - 1 as the run filmed them (their stored cameras).
void film_stored_frames(const std::filesystem::path& folder, int count, FrameViews& views,
                        render::MovieSink& pipeline, ProgressDisplay& display) {
  const Stopwatch clock;
  for (int k = 0; k < count; ++k) {
    pipeline.submit(views.refilm(io::read_frame(io::frame_path(folder, k)), false));
    const double wall = clock.seconds();
    display.show(fmt::format("filming the movie from its frame data: frame {} / {}  wall {}",
                             k + 1, count, format_clock(wall)),
                 wall, k + 1 == count);
  }
  display.finish();
}

// The scene to run and, when resuming, the checkpoint to go on from; exit status 2 with one
// line for either that cannot be used.
struct RunInput {
  Scene scene;
  std::optional<io::Checkpoint> checkpoint;
};

std::optional<RunInput> read_input(const RunOptions& options) {
  RunInput input;
  try {
    if (!options.resume) {
      input.scene = load_scene(options.scene, options.overrides);
      return input;
    }
    const std::filesystem::path file = io::checkpoint_path(*options.resume);
    std::error_code ignored;
    if (!std::filesystem::exists(file, ignored)) {
      fmt::print(stderr,
                 "sphlab: error: {} holds no checkpoint ({}): a run writes one every [output] "
                 "checkpoint_minutes of wall time and when SIGINT or SIGTERM stops it\n",
                 elide(options.resume->string(), 200), elide(file.string(), 200));
      return std::nullopt;
    }
    input.checkpoint = io::read_checkpoint(file);
    const io::Checkpoint& c = *input.checkpoint;
    input.scene = options.scene.empty()
                      ? load_scene_text(c.scene_file, c.scene_toml, options.overrides)
                      : load_scene(options.scene, options.overrides);
    if (const auto differences = scene_differences(c.scene_toml, input.scene.resolved_toml);
        !differences.empty()) {
      std::string list;
      for (const auto& d : differences) list += (list.empty() ? "" : "; ") + d;
      fmt::print(stderr,
                 "sphlab: error: {}: the scene differs from the one its checkpoint was written "
                 "from, in {} key(s): {}. A resumed run must be the same run (re-film a "
                 "finished run with sphlab render; start another with sphlab run)\n",
                 elide(file.string(), 200), differences.size(), elide(list, 600));
      return std::nullopt;
    }
  } catch (const SceneError& error) {
    fmt::print(stderr, "sphlab: error: {}\n", error.what());
    return std::nullopt;
  } catch (const io::CheckpointError& error) {
    fmt::print(stderr, "sphlab: error: {}\n", error.what());
    return std::nullopt;
  }
  return input;
}

// Everything a checkpoint holds that the run command keeps itself.
struct CheckpointStats {
  int written = 0;
  std::uintmax_t bytes = 0;  // of the last
  double seconds = 0;        // writing them all
};

struct RunRecord {
  Diagnostics first, last_output;
  int outputs_done = 0;  // output index of the last on_output call
  double first_step = 0;
  double particle_steps = 0;
  double wall_before = 0;  // of the earlier parts of a resumed run
};

}  // namespace

int run_command(const RunOptions& options) {
  end_with_supervising_timeout();
  StopSignals stop;
  std::optional<RunInput> input = read_input(options);
  if (!input) return 2;
  const Scene& scene = input->scene;
  std::optional<io::Checkpoint>& checkpoint = input->checkpoint;
  const double neighbours =
      scene.physics.hydro.enabled ? scene.physics.hydro.smoothing.target_neighbours : 0;
  const std::string problem = memory_problem(scene.particles, neighbours, omp_get_max_threads());
  if (!problem.empty()) {
    fmt::print(stderr, "sphlab: error: {}: resolution.particles = {}: {}\n",
               elide(scene.file.string(), 200), scene.particles, problem);
    return 2;
  }
  let_waiting_threads_sleep();
  // Held until the run returns: no other run writes here meanwhile (declared first, so released
  // after every output below is finished or removed).
  std::optional<RunFolder> owned;
  try {
    const std::filesystem::path out =
        options.resume ? *options.resume
                       : options.out.value_or(std::filesystem::path("output") / scene.file.stem());
    owned.emplace(out);
  } catch (const FolderError& error) {
    fmt::print(stderr, "sphlab: error: {}\n", error.what());
    return 2;
  }
  const std::filesystem::path& folder = owned->path();
  const std::string stem = scene.file.stem().string();

  ProgressDisplay display(scene.units);
  display.message(fmt::format("sphlab: {} — {} particles, {} threads", elide(scene.title),
                              scene.particles, omp_get_max_threads()));
  std::optional<Simulation> simulation;
  RunRecord record;
  if (checkpoint) {
    io::Checkpoint& c = *checkpoint;
    if (c.threads != omp_get_max_threads())
      display.message(fmt::format(
          "  note: the checkpoint was written by a run on {} threads and this one has {}: the "
          "steps equal the uninterrupted run's to the bit only on the same count",
          c.threads, omp_get_max_threads()));
    simulation.emplace(run_physics(scene), std::move(c.gas), std::move(c.points));
    simulation->resume(c.stepping);
    record = {.first = c.drive.first,
              .last_output = c.drive.last,
              .outputs_done = c.drive.output,
              .first_step = c.drive.first_step,
              .particle_steps = c.particle_steps,
              .wall_before = c.wall_seconds};
    display.message(fmt::format("  resumed from {} at t = {:.4g} {} (step {}, output {})",
                                io::checkpoint_path(folder).string(),
                                c.stepping.time / scene.units.time, scene.units.time_name,
                                c.stepping.steps, c.drive.output));
  } else {
    const Stopwatch setup_clock;
    InitialState initial;
    try {
      initial = build_initial_state(scene, [&](const std::string& line) {
        if (stop.received()) throw StopRequested{stop.received()};
        display.message("  " + line);
      });
    } catch (const UnstableSetup& error) {
      fmt::print(stderr, "sphlab: the set-up is unstable: {}\n", error.what());
      return 3;
    } catch (const StopRequested& request) {
      fmt::print(stderr, "sphlab: stopped by signal {} while setting up; nothing to keep\n",
                 request.signal);
      return 128 + request.signal;
    }
    simulation.emplace(initial.physics, std::move(initial.gas), std::move(initial.points));
    simulation->set_time(scene.start_time);
    const int sweeps = simulation->initialise(true);
    const Diagnostics start = simulation->diagnostics();
    if (simulation->gas().size() > 0)
      display.message(fmt::format(
          "  smoothing lengths relaxed in {} sweeps: {:.1f} neighbours on average (target {}); "
          "softening {:.3g} {}; set-up {:.1f} s",
          sweeps, start.mean_neighbours, scene.physics.hydro.smoothing.target_neighbours,
          initial.physics.gravity.softening / scene.units.length, scene.units.length_name,
          setup_clock.seconds()));
    else
      display.message(fmt::format("  point masses only, no gas; set-up {:.1f} s", setup_clock.seconds()));
    report_jeans_ratios(scene, *simulation, display);
    record.first_step = simulation->smallest_step();
  }
  Simulation& sim = *simulation;

  FrameViews views(scene);
  if (checkpoint && checkpoint->camera_follows)
    views.restore_follow_state({checkpoint->camera_smoothed, checkpoint->camera_time});
  render::MovieSettings movie;
  movie.render = views.settings(sim);
  // A resumed run films its movie from the frame data when it ends, every frame with the
  // settings the run began with (its colour range came from the first state), so that the
  // movie is the uninterrupted run's; it keeps simulating meanwhile, instead of first drawing
  // the frames before its checkpoint again.
  bool film_at_end = false;
  if (checkpoint && scene.frame_data) {
    try {
      movie.render = io::read_run_record(folder).settings;
      film_at_end = true;
    } catch (const io::FrameDataError& error) {
      display.message(fmt::format("  note: {}; the movie will hold only the frames from here on",
                                  error.what()));
    }
  } else if (checkpoint) {
    display.message("  note: [output] frame_data = false, so the movie will hold only the frames "
                    "from here on");
  }
  movie.video.width = movie.render.width;
  movie.video.height = movie.render.height;
  movie.video.fps = scene.fps;
  movie.video.output = folder / (stem + ".mp4");
  if (options.frames || scene.render.write_frames) movie.frame_folder = folder / "frames";
  std::unique_ptr<render::MovieSink> pipeline;
  if (!film_at_end) pipeline = render::open_movie(movie);
  std::optional<DiagnosticsCsv> csv;
  std::optional<StepLog> step_log;
  if (checkpoint) {
    csv.emplace(folder / "diagnostics.csv", checkpoint->diagnostics_csv);
    step_log.emplace(folder / "steps.log", checkpoint->steps_log);
  } else {
    csv.emplace(folder / "diagnostics.csv");
    step_log.emplace(folder / "steps.log");
  }
  io::SnapshotSeries snapshots(scene, sim, folder);
  if (checkpoint) snapshots.resume(checkpoint->snapshots);
  int frames = checkpoint ? checkpoint->frames : 0;  // in the movie, earlier parts included
  // A resumed run keeps the frames stored before its checkpoint.
  io::FrameDataSeries frame_data(folder, scene.frame_data,
                                 {scene.file.string(), scene.resolved_toml, scene.fps, movie.render},
                                 static_cast<std::size_t>(frames));

  const Schedule schedule{.start = scene.start_time,
                          .interval = scene.output_interval,
                          .end = scene.end_time,
                          .landing = Schedule::Landing::outputs};
  const HealthLimits limits{.max_energy_error = scene.max_energy_error};
  const Stopwatch run_clock;

  const std::filesystem::path checkpoint_file = io::checkpoint_path(folder);
  const double checkpoint_seconds = 60 * scene.checkpoint_minutes;
  double last_checkpoint = 0;
  CheckpointStats checkpoints;
  auto write_checkpoint = [&](const Simulation& s) {
    const Stopwatch clock;
    io::Checkpoint c;
    c.scene_toml = scene.resolved_toml;
    c.scene_file = scene.file.string();
    c.threads = omp_get_max_threads();
    c.gas = s.gas();
    c.points = s.points();
    c.stepping = s.stepping_state();
    c.drive = {.output = record.outputs_done,
               .first = record.first,
               .last = record.last_output,
               .first_step = record.first_step};
    c.particle_steps = record.particle_steps;
    c.wall_seconds = record.wall_before + run_clock.seconds();
    c.diagnostics_csv = csv->text_so_far();
    c.steps_log = step_log->text_so_far();
    c.snapshots = snapshots.progress();
    c.frames = frames;
    if (const auto follow = views.follow_state()) {
      c.camera_follows = true;
      c.camera_smoothed = follow->smoothed;
      c.camera_time = follow->last_time;
    }
    checkpoints.bytes = io::write_checkpoint(checkpoint_file, c);
    checkpoints.seconds += clock.seconds();
    ++checkpoints.written;
  };
  // Only a state the health checks pass is worth continuing from (they run after on_step).
  auto healthy = [&](const Simulation& s) {
    const Diagnostics now = s.diagnostics();
    return now.finite() && conservation_errors(record.first, now).energy <= limits.max_energy_error;
  };

  Progress progress{.end_time = scene.end_time};
  double last_report = -1;
  auto report = [&](const Simulation& s, bool finished) {
    progress.time = s.time();
    progress.steps = s.steps();
    progress.particles = s.gas().size();
    progress.wall_seconds = record.wall_before + run_clock.seconds();
    progress.finished = finished;
    const double done = (s.time() - schedule.start) / (scene.end_time - schedule.start);
    progress.eta_seconds = finished ? 0 : done > 0.01 ? progress.wall_seconds * (1 - done) / done : -1;
    display.update(progress);
  };
  Observer observer;
  observer.on_step = [&](Simulation& s, const StepRecord& step) {
    step_log->write(step);
    record.particle_steps += static_cast<double>(step.active);
    const double wall = run_clock.seconds();
    if (wall - last_report >= progress_refresh_seconds) {
      last_report = wall;
      report(s, false);
    }
    const bool due = checkpoint_seconds > 0 && wall - last_checkpoint >= checkpoint_seconds;
    if (step.synchronised && (due || stop.received()) && healthy(s)) {
      write_checkpoint(s);
      last_checkpoint = run_clock.seconds();
      if (stop.received()) return Verdict::stop;
    }
    return Verdict::go_on;
  };
  observer.on_output = [&](Simulation& s, int output, const Diagnostics& d) {
    csv->write(d, s.steps(), s.gas().size());
    io::FrameRecord frame = views.record(s);
    if (frame_data.enabled()) frame_data.submit(frame);
    if (pipeline) pipeline->submit(std::move(frame.view));
    ++frames;
    snapshots.on_output(s, output);
    if (output == 0) record.first = d;
    record.outputs_done = output;
    record.last_output = d;
    ++progress.outputs;
    return Verdict::go_on;
  };
  const DriveResume resume{.output = record.outputs_done,
                           .first = record.first,
                           .last = record.last_output,
                           .first_step = record.first_step};
  const DriveOutcome outcome = drive(sim, schedule, limits, observer, checkpoint ? &resume : nullptr);
  const bool stopped = outcome.status == DriveOutcome::Status::stopped_by_observer;
  // The final state, unless the run went unstable (that state cannot be trusted) or was stopped
  // (the run is not over).
  if (outcome.status == DriveOutcome::Status::finished)
    snapshots.on_output(sim, outcome.outputs - 1, true);
  if (snapshots.written() > 0)
    display.message(fmt::format("  {} snapshots in {}: {:.1f} MB, {:.2f} s writing",
                                snapshots.written(), snapshots.folder().string(),
                                snapshots.bytes() / 1e6, snapshots.seconds()));
  if (checkpoints.written > 0)
    display.message(fmt::format("  {} checkpoint(s) written to {}: {:.1f} MB, {:.2f} s writing",
                                checkpoints.written, checkpoint_file.string(),
                                checkpoints.bytes / 1e6, checkpoints.seconds));
  frame_data.finish();
  if (frame_data.written() > 0 && frame_data.particle_frames() > 0)
    display.message(fmt::format(
        "  {} frames of frame data in {}: {:.1f} MB ({:.1f} bytes per particle per frame), "
        "{:.2f} s writing beside the run ({:.2f} s of CPU)",
        frame_data.written(), frame_data.folder().string(), frame_data.bytes() / 1e6,
        frame_data.bytes() / std::max<double>(frame_data.particle_frames(), 1),
        frame_data.seconds(), frame_data.cpu_seconds()));
  report(sim, true);
  display.finish();
  if (film_at_end) {
    pipeline = render::open_movie(movie);
    film_stored_frames(folder, frames, views, *pipeline, display);
  }
  pipeline->finish();
  csv->commit();
  step_log->commit();

  const render::PipelineStats video = pipeline->stats();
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
      scene.fps, (folder / "diagnostics.csv").string(), sim.steps(),
      record.particle_steps / std::max(record.wall_before + outcome.wall_seconds, 1e-9),
      omp_get_max_threads(), record.wall_before + outcome.wall_seconds, video.frames_done / std::max(video.render_seconds, 1e-9),
      video.frames_done / std::max(video.encode_seconds, 1e-9), video.submit_blocked_seconds,
      errors.energy, errors.momentum, errors.angular_momentum);
  if (sim.accreted_particles() > 0) {
    const Simulation::AccretionBalance balance = sim.accretion_balance();
    fmt::print("  sinks: {} formed, {} gas particles accreted; the merges changed total mass by "
               "{:.1e} and linear momentum by {:.1e} (relative, largest single step)\n",
               sim.sinks_formed(), sim.accreted_particles(), balance.mass, balance.momentum);
  }
  if (stopped && stop.received()) {
    fmt::print(stderr,
               "sphlab: stopped by signal {} at t = {:.4g} {}; the movie and diagnostics hold "
               "the run so far, and {} the state to continue from: sphlab resume {}\n",
               stop.received(), sim.time() / scene.units.time, scene.units.time_name,
               checkpoint_file.string(), folder.string());
    return stop.exit_status();
  }
  if (!outcome.stable()) {
    fmt::print(stderr, "sphlab: the run went unstable and stopped: {}\n", outcome.diagnosis);
    fmt::print(stderr, "sphlab: kept the movie and diagnostics up to the last good output\n");
    return 3;
  }
  return 0;
}

}  // namespace sphlab::app
