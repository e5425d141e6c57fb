#include "sim/app/bench_command.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <memory>
#include <string>

#include "render/media.hpp"
#include "sim/app/bench_gravity.hpp"
#include "sim/app/bench_step.hpp"
#include "sim/app/bench_timesteps.hpp"

namespace sphlab::app {

namespace {

struct RenderBenchCommand {
  render::RenderBenchOptions options;
  std::string mode = "sprites";
  bool json = false;
};

void run_render_bench(RenderBenchCommand command) {
  command.options.mode = command.mode == "column" ? render::ColourMode::column_density
                                                  : render::ColourMode::sprites;
  const render::RenderBenchResult r = render::run_render_bench(command.options);
  if (command.json)
    fmt::print("{{\"bench\": \"render\", \"n\": {}, \"width\": {}, \"height\": {}, \"mode\": "
               "\"{}\", \"trail_frames\": {}, \"frames\": {}, \"threads\": {}, \"render_fps\": "
               "{:.4g}, \"median_render_fps\": {:.4g}, \"encode_fps\": {:.4g}}}\n",
               r.particles, r.width, r.height, command.mode, command.options.trail_frames, r.frames,
               omp_get_max_threads(), r.render_fps, r.median_render_fps, r.encode_fps);
  else
    fmt::print("render {} particles at {}x{} ({}): {:.1f} frames/s drawing (median frame {:.1f}), "
               "{:.1f} frames/s encoding\n",
               r.particles, r.width, r.height, command.mode, r.render_fps, r.median_render_fps,
               r.encode_fps);
}

}  // namespace

void add_bench_commands(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks behind the performance figures");
  bench->require_subcommand(1);

  auto render_command = std::make_shared<RenderBenchCommand>();
  render::RenderBenchOptions& r = render_command->options;
  CLI::App* render = bench->add_subcommand(
      "render", "Frames per second of the OSMesa renderer and of the H.264 encoder, measured apart");
  render->add_option("--n", r.particles, "Particles (a Plummer-like cloud)");
  render->add_option("--width", r.width, "Frame width (even)");
  render->add_option("--height", r.height, "Frame height (even)");
  render->add_option("--frames", r.frames, "Frames to time");
  render->add_option("--mode", render_command->mode, "sprites (density colour) or column (density)")
      ->check(CLI::IsMember({"sprites", "column"}));
  render->add_option("--trails", r.trail_frames, "Also draw trails this many frames long");
  render->add_flag("!--no-encode", r.encode, "Skip timing the H.264 encoder");
  render->add_flag("--json", render_command->json, "One JSON object per line");
  render->callback([render_command] { run_render_bench(*render_command); });

  add_gravity_bench(*bench);
  add_neighbour_bench(*bench);
  add_momentum_bench(*bench);
  add_timestep_bench(*bench);
  add_step_bench(*bench);
}

}  // namespace sphlab::app
