// A command-line front end to render::bench_render for measuring the renderer alone:
//   sphlab_render_bench [--n N] [--width W] [--height H] [--frames F] [--mode sprites|column]
//                       [--trails K] [--encode] [--repeat R]
// Prints one line per repeat with the mean and median frame rates.
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "render/allocator_tuning.hpp"
#include "render/bench.hpp"

int main(int argc, char** argv) {
  using namespace sphlab::render;
  tune_allocator_for_rendering();
  RenderBenchOptions options;
  options.encode = false;
  int repeat = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a value");
      return argv[++i];
    };
    if (flag == "--n") {
      options.particles = std::stoul(value());
    } else if (flag == "--width") {
      options.width = std::stoi(value());
    } else if (flag == "--height") {
      options.height = std::stoi(value());
    } else if (flag == "--frames") {
      options.frames = std::stoi(value());
    } else if (flag == "--mode") {
      const std::string mode = value();
      if (mode != "sprites" && mode != "column")
        throw std::invalid_argument("unknown mode " + mode);
      options.mode = mode == "column" ? ColourMode::column_density : ColourMode::sprites;
    } else if (flag == "--trails") {
      options.trail_frames = std::stoi(value());
    } else if (flag == "--encode") {
      options.encode = true;
    } else if (flag == "--repeat") {
      repeat = std::stoi(value());
    } else {
      std::fprintf(stderr, "unknown option %s\n", flag.c_str());
      return 2;
    }
  }
  for (int r = 0; r < repeat; ++r) {
    const RenderBenchResult result = bench_render(options);
    std::printf("%s %zu particles at %dx%d: %.1f frames/s mean, %.1f median",
                options.mode == ColourMode::column_density ? "column" : "sprites", result.particles,
                result.width, result.height, result.render_fps, result.median_render_fps);
    if (options.encode) std::printf(", encoding %.1f frames/s", result.encode_fps);
    std::printf("\n");
  }
}
