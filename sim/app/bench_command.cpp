#include "sim/app/bench_command.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <memory>

#include "render/bench.hpp"
#include "sim/app/bench_gravity.hpp"
#include "sim/app/bench_timesteps.hpp"

namespace sphlab::app {

namespace {

struct RenderBenchOptions {
  std::size_t particles = 100000;
  int width = 1280, height = 720, frames = 60;
  bool json = false;
};

void run_render_bench(const RenderBenchOptions& o) {
  const render::RenderBenchResult r = render::bench_render(o.particles, o.width, o.height, o.frames);
  if (o.json)
    fmt::print("{{\"bench\": \"render\", \"n\": {}, \"width\": {}, \"height\": {}, \"frames\": {}, "
               "\"threads\": {}, \"render_fps\": {:.4g}, \"encode_fps\": {:.4g}}}\n",
               r.particles, r.width, r.height, r.frames, omp_get_max_threads(), r.render_fps,
               r.encode_fps);
  else
    fmt::print("render {} particles at {}x{}: {:.1f} frames/s drawing, {:.1f} frames/s encoding\n",
               r.particles, r.width, r.height, r.render_fps, r.encode_fps);
}

}  // namespace

void add_bench_commands(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks behind the performance figures");
  bench->require_subcommand(1);

  auto render_options = std::make_shared<RenderBenchOptions>();
  CLI::App* render = bench->add_subcommand(
      "render", "Frames per second of the OSMesa renderer and of the H.264 encoder, measured apart");
  render->add_option("--n", render_options->particles, "Particles (a Plummer-like cloud)");
  render->add_option("--width", render_options->width, "Frame width (even)");
  render->add_option("--height", render_options->height, "Frame height (even)");
  render->add_option("--frames", render_options->frames, "Frames to time");
  render->add_flag("--json", render_options->json, "One JSON object per line");
  render->callback([render_options] { run_render_bench(*render_options); });

  add_gravity_bench(*bench);
  add_neighbour_bench(*bench);
  add_momentum_bench(*bench);
  add_timestep_bench(*bench);
}

}  // namespace sphlab::app
