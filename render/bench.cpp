#include "render/bench.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/plummer.hpp"
#include "common/stopwatch.hpp"
#include "render/frame.hpp"
#include "render/particle_renderer.hpp"
#include "render/trails.hpp"
#include "render/vec3.hpp"
#include "render/video_encoder.hpp"

namespace sphlab::render {
namespace {

constexpr std::size_t kMaxStoredFrames = 32;

// A Plummer sphere of unit mass and scale radius cut off at 10 scale radii: the far tail would
// only shrink the visible cloud.
FrameView plummer_cloud(std::size_t particles) {
  const auto positions = plummer_positions(particles, 20240531, 1.0, plummer_mass_within(10.0));
  FrameView frame;
  frame.position.reserve(3 * particles);
  frame.smoothing_length.reserve(particles);
  frame.scalar.reserve(particles);
  const double particle_mass = 1.0 / static_cast<double>(particles);
  frame.mass.assign(particles, static_cast<float>(particle_mass));
  frame.body.assign(particles, 0);
  frame.body_colours = {{0.9f, 0.6f, 0.3f}};
  frame.id.resize(particles);
  std::iota(frame.id.begin(), frame.id.end(), 0u);
  for (const std::array<double, 3>& p : positions) {
    for (const double x : p) frame.position.push_back(static_cast<float>(x));
    const double density = plummer_density(length(p));
    // SPH-like support radius: about two interparticle spacings at the local density.
    frame.smoothing_length.push_back(static_cast<float>(2.0 * std::cbrt(particle_mass / density)));
    frame.scalar.push_back(static_cast<float>(density));
  }
  frame.markers.push_back(Marker{{0, 0, 0}, 0.05, {0.6f, 0.8f, 1.0f}});
  return frame;
}

// How far the cloud turns between frames when drawing trails: a visible arc over a few frames.
constexpr double kTrailTurnRadians = 0.02;

void turn_about_z(FrameView& frame, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  for (std::size_t i = 0; i < frame.size(); ++i) {
    float* p = frame.position.data() + 3 * i;
    const double x = p[0], y = p[1];
    p[0] = static_cast<float>(c * x - s * y);
    p[1] = static_cast<float>(s * x + c * y);
  }
}

// The camera turns as a scene's orbiting camera does, one turn in 20 s of 30 fps video: frame
// cost depends on how much the view changes between frames (the splat order carries over), so
// a bench that spun the camera once round in however many frames it drew would make short runs
// look far slower per frame than long ones.
constexpr int kFramesPerTurn = 600;

Camera orbiting_camera(int frame) {
  const double angle = 2.0 * std::numbers::pi * frame / kFramesPerTurn;
  Camera camera;
  camera.position = {6.0 * std::cos(angle), 1.5, 6.0 * std::sin(angle)};
  camera.target = {0, 0, 0};
  return camera;
}

// Frame i of a run that plays the stored frames forwards, then backwards, and so on.
std::size_t back_and_forth(std::size_t i, std::size_t stored) {
  if (stored == 1) return 0;
  const std::size_t period = 2 * (stored - 1);
  const std::size_t phase = i % period;
  return phase < stored ? phase : period - phase;
}

}  // namespace

RenderBenchResult bench_render(const RenderBenchOptions& options) {
  if (options.frames <= 0) throw std::invalid_argument("bench_render needs at least one frame");
  RenderSettings settings;
  settings.width = options.width;
  settings.height = options.height;
  settings.mode = options.mode;
  settings.colour = {ColourMap::hot, plummer_density(5.0), plummer_density(0.0), true};

  settings.trail_frames = options.trail_frames;

  FrameView frame = plummer_cloud(options.particles);
  ParticleRenderer renderer(options.width, options.height);
  TrailHistory trails(std::max(options.trail_frames, 1));
  // Warm-up: compiles shaders, sizes buffers, sets the range, and fills the trails' history.
  for (int i = 0; i < std::max(options.trail_frames, 1); ++i) {
    frame.camera = orbiting_camera(0);
    renderer.draw(frame, settings, trails);
    trails.remember(frame);
    turn_about_z(frame, kTrailTurnRadians);
  }

  std::vector<Image> stored;
  std::vector<double> seconds;
  for (int i = 0; i < options.frames; ++i) {
    frame.camera = orbiting_camera(i);
    Image image = renderer.draw(frame, settings, trails);
    if (options.trail_frames > 0) {
      trails.remember(frame);
      turn_about_z(frame, kTrailTurnRadians);
    }
    seconds.push_back(renderer.last_draw_seconds());
    if (options.encode && stored.size() < kMaxStoredFrames) stored.push_back(std::move(image));
  }
  const double render_seconds = std::accumulate(seconds.begin(), seconds.end(), 0.0);
  std::nth_element(seconds.begin(), seconds.begin() + options.frames / 2, seconds.end());
  const double median_seconds = seconds[static_cast<std::size_t>(options.frames / 2)];

  double encode_fps = 0;
  if (options.encode) {
    VideoSettings video;
    video.output = options.movie.value_or(std::filesystem::temp_directory_path() /
                                          ("sphlab-bench-" + std::to_string(::getpid()) + ".mp4"));
    video.width = options.width;
    video.height = options.height;
    double encode_seconds = 0;
    {
      VideoEncoder encoder(video);
      const Stopwatch encoding;
      for (int i = 0; i < options.frames; ++i) {
        encoder.write_frame(stored[back_and_forth(static_cast<std::size_t>(i), stored.size())]);
      }
      encoder.finish();
      encode_seconds = encoding.seconds();
    }
    if (!options.movie) std::filesystem::remove(video.output);
    encode_fps = options.frames / encode_seconds;
  }

  return RenderBenchResult{options.particles,
                           options.width,
                           options.height,
                           options.frames,
                           options.frames / render_seconds,
                           encode_fps,
                           1 / median_seconds,
                           options.mode};
}

RenderBenchResult bench_render(std::size_t particles, int width, int height, int frames) {
  RenderBenchOptions options;
  options.particles = particles;
  options.width = width;
  options.height = height;
  options.frames = frames;
  return bench_render(options);
}

}  // namespace sphlab::render
