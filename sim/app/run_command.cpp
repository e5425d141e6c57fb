#include "sim/app/run_command.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "render/movie_pipeline.hpp"
#include "sim/analytic/jeans.hpp"
#include "sim/app/frame_view.hpp"
#include "sim/app/progress_display.hpp"
#include "sim/run/diagnostics_csv.hpp"
#include "sim/run/runner.hpp"
#include "sim/run/step_log.hpp"
#include "sim/scene/build.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/scene_error.hpp"

namespace sphlab::app {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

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

// Relative change of a conserved vector, against a scale that is never zero.
double relative_change(const Vec3& now, const Vec3& then, double scale) {
  return (now - then).norm() / scale;
}

}  // namespace

int run_command(const RunOptions& options) {
  Scene scene;
  try {
    scene = load_scene(options.scene, options.overrides);
  } catch (const SceneError& error) {
    fmt::print(stderr, "sphlab: error: {}\n", error.what());
    return 2;
  }
  const std::filesystem::path folder =
      options.out.value_or(std::filesystem::path("output") / scene.file.stem());
  const std::string stem = scene.file.stem().string();
  std::filesystem::create_directories(folder);

  ProgressDisplay display(scene.units);
  display.message(fmt::format("sphlab: {} — {} particles, {} threads", scene.title, scene.particles,
                              omp_get_max_threads()));
  const auto setup_start = std::chrono::steady_clock::now();
  InitialState initial =
      build_initial_state(scene, [&](const std::string& line) { display.message("  " + line); });
  Simulation sim(initial.physics, std::move(initial.gas), std::move(initial.points));
  sim.set_time(scene.start_time);
  const int sweeps = sim.initialise(true);
  const Diagnostics start = sim.diagnostics();
  display.message(fmt::format(
      "  smoothing lengths relaxed in {} sweeps: {:.1f} neighbours on average (target {}); "
      "softening {:.3g} {}; set-up {:.1f} s",
      sweeps, start.mean_neighbours, scene.physics.hydro.smoothing.target_neighbours,
      initial.physics.gravity.softening / scene.units.length, scene.units.length_name,
      seconds_since(setup_start)));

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

  const RunPlan plan{scene.end_time, scene.output_interval, scene.max_energy_error};
  const RunOutcome outcome = run_to_end(
      sim, plan, csv, step_log,
      [&](const Simulation& s, int) { pipeline.submit(views.view(s)); },
      [&](const Progress& p) { display.update(p); });
  display.finish();
  pipeline.finish();
  csv.commit();
  step_log.commit();

  const render::PipelineStats video = pipeline.stats();
  const Diagnostics& a = outcome.first;
  const Diagnostics& b = outcome.last;
  double momentum_scale = 0, mass = 0;
  for (std::size_t i = 0; i < sim.gas().size(); ++i) {
    momentum_scale += sim.gas().mass[i] * sim.gas().velocity[i].norm();
    mass += sim.gas().mass[i];
  }
  for (const auto& p : sim.points())
    if (!p.fixed) momentum_scale += p.mass * p.velocity.norm();
  const double energy_scale =
      std::abs(a.kinetic_energy) + std::abs(a.internal_energy) + std::abs(a.potential_energy);
  fmt::print(
      "sphlab: wrote {} ({} frames, {:.1f} s at {} fps), {} and steps.log\n"
      "  {} steps, {:.3g} particle-force evaluations/s on {} threads, run {:.1f} s\n"
      "  render {:.1f} frames/s, encode {:.1f} frames/s, simulation waited {:.2f} s for the "
      "encoder\n"
      "  energy error |E - E0| / (|E_kin| + |E_int| + |E_pot|)_0 = {:.2e} (accretion counted); "
      "momentum change "
      "|p - p0| / sum m|v| = {:.2e}; angular momentum change |L - L0| / |L0| = {:.2e}\n",
      movie.video.output.string(), video.frames_done, video.frames_done / double(scene.fps),
      scene.fps, (folder / "diagnostics.csv").string(), outcome.steps,
      outcome.particle_steps / std::max(outcome.wall_seconds, 1e-9), omp_get_max_threads(),
      outcome.wall_seconds, video.frames_done / std::max(video.render_seconds, 1e-9),
      video.frames_done / std::max(video.encode_seconds, 1e-9), video.submit_blocked_seconds,
      std::abs(b.conserved_energy() - a.conserved_energy()) / energy_scale,
      relative_change(b.momentum, a.momentum, std::max(momentum_scale, 1e-300)),
      relative_change(b.angular_momentum, a.angular_momentum,
                      std::max(a.angular_momentum.norm(), 1e-300)));
  if (sim.accreted_particles() > 0) {
    const Simulation::AccretionBalance balance = sim.accretion_balance();
    fmt::print("  sinks: {} formed, {} gas particles accreted; the merges changed total mass by "
               "{:.1e} and linear momentum by {:.1e} (relative, largest single step)\n",
               sim.sinks_formed(), sim.accreted_particles(), balance.mass, balance.momentum);
  }
  if (!outcome.stable) {
    fmt::print(stderr, "sphlab: the run went unstable and stopped: {}\n", outcome.diagnosis);
    fmt::print(stderr, "sphlab: kept the movie and diagnostics up to the last good output\n");
    return 3;
  }
  return 0;
}

}  // namespace sphlab::app
