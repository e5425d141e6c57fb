#include "sim/app/render_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "common/stopwatch.hpp"
#include "common/text.hpp"
#include "render/media.hpp"
#include "render/trails.hpp"
#include "sim/app/frame_view.hpp"
#include "sim/app/progress_display.hpp"
#include "sim/app/run_folder.hpp"
#include "sim/io/frame_data.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/scene_error.hpp"

namespace sphlab::app {

namespace {

namespace fs = std::filesystem;

// Bad input to `render` (exit 2), one sentence.
class RenderInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What changes only how the stored frames are drawn and encoded. Anything else would need the
// simulation run again: the frames hold its outcome, not its inputs.
constexpr std::array<std::string_view, 2> presentation_tables{"render.", "camera."};
constexpr std::array<std::string_view, 5> presentation_keys{
    "resolution.width", "resolution.height", "output.fps", "output.frames", "title"};

bool presentation_key(std::string_view key) {
  return std::any_of(presentation_tables.begin(), presentation_tables.end(),
                     [&](std::string_view t) { return key.starts_with(t); }) ||
         std::find(presentation_keys.begin(), presentation_keys.end(), key) != presentation_keys.end();
}

std::string override_key(const std::string& assignment) {
  return assignment.substr(0, assignment.find('='));
}

void check_presentation_only(const std::vector<std::string>& overrides) {
  for (const std::string& assignment : overrides) {
    const std::string key = override_key(assignment);
    if (!presentation_key(key))
      throw RenderInputError(fmt::format(
          "--set {}: render draws the stored frames again and cannot change the simulation; "
          "run it again with sphlab run SCENE --set {} (render takes render.*, camera.*, "
          "resolution.width, resolution.height, output.fps, output.frames and title)",
          elide(key, 100), elide(assignment, 100)));
  }
}

bool sets_camera(const std::vector<std::string>& overrides) {
  return std::any_of(overrides.begin(), overrides.end(),
                     [](const std::string& a) { return override_key(a).starts_with("camera."); });
}

// The stored frames of `run`, or why there are none and how to get them.
std::vector<fs::path> stored_frames(const fs::path& run) {
  std::error_code error;
  if (!fs::is_directory(run, error))
    throw RenderInputError(fmt::format("{}: no such run folder", run.string()));
  std::vector<fs::path> frames = io::list_frames(run);
  if (frames.empty() || !fs::exists(io::run_record_path(run), error))
    throw RenderInputError(fmt::format(
        "{}: no frame data ({} is missing); sphlab run stores it while [output] frame_data = true "
        "(the default): run the scene again with --out {}",
        run.string(), (frames.empty() ? io::frame_path(run, 0) : io::run_record_path(run)).string(),
        run.string()));
  return frames;
}

// The run coloured by a quantity with a range taken from its first state, in double precision;
// a re-render colouring by the same quantity over the same range given keeps that range exactly
// (from the stored first frame's floats it would differ in the last digits).
void hold_run_colours(render::RenderSettings& settings, const Scene& scene, const Scene& run_scene,
                      const render::RenderSettings& run_settings) {
  const RenderSpec& now = scene.render;
  const RenderSpec& then = run_scene.render;
  if (now.colour_by == then.colour_by && now.colour_min == then.colour_min &&
      now.colour_max == then.colour_max) {
    settings.colour.min = run_settings.colour.min;
    settings.colour.max = run_settings.colour.max;
    settings.colour.logarithmic = run_settings.colour.logarithmic;
  }
}

// Everything a re-render draws from: the stored frames, the run's scene with the overrides,
// the views of its camera path, the first frame (read once, it fixes the colour range) and the
// settings.
struct Refilm {
  explicit Refilm(const RenderOptions& options)
      : frames(stored_frames(options.run)),
        run(io::read_run_record(options.run)),
        scene(load_scene_text(run.scene_file, run.scene_toml, options.overrides)),
        new_camera(sets_camera(options.overrides)),
        views(scene),
        first(io::read_frame(frames.front())),
        settings(views.settings(first)) {
    hold_run_colours(settings, scene, load_scene_text(run.scene_file, run.scene_toml, {}),
                     run.settings);
  }
  Refilm(const Refilm&) = delete;
  Refilm& operator=(const Refilm&) = delete;

  const std::vector<fs::path> frames;
  const io::FrameDataRun run;
  const Scene scene;
  const bool new_camera;
  FrameViews views;  // holds a reference to scene
  io::FrameRecord first;
  render::RenderSettings settings;
};

// The stored frame nearest `time` (s): frames are at start + k * interval, as the run landed them.
std::size_t nearest_frame(const Scene& scene, double time, std::size_t count) {
  const double k = std::round((time - scene.start_time) / scene.output_interval);
  return static_cast<std::size_t>(std::clamp(k, 0.0, static_cast<double>(count - 1)));
}

// One frame drawn as the movie draws it: after the frames whose state it depends on (the first,
// which fixes an automatic column-density range; the trail's frames; a following camera's
// smoothing through every earlier frame).
render::Image draw_still(Refilm& r, std::size_t k) {
  const render::RenderSettings& s = r.settings;
  const std::unique_ptr<render::FrameDrawer> renderer = render::open_renderer(s.width, s.height);
  std::optional<render::TrailHistory> trails;
  if (s.trail_frames > 0) trails.emplace(s.trail_frames);
  const bool first_fixes_range = s.mode == render::ColourMode::column_density && s.column.automatic;
  const bool following = r.new_camera && r.scene.camera.mode == CameraSpec::Mode::follow;
  for (std::size_t j = 0; j <= k; ++j) {
    const bool in_trail = trails && j + static_cast<std::size_t>(s.trail_frames) > k;
    const bool needed = j == k || (j == 0 && first_fixes_range) || in_trail;
    if (!needed) {
      if (following) r.views.follow_to(io::read_frame_bodies(r.frames[j]));
      continue;
    }
    const render::FrameView frame =
        r.views.refilm(j == 0 ? std::move(r.first) : io::read_frame(r.frames[j]), r.new_camera);
    if (j == k) return trails ? renderer->draw(frame, s, *trails) : renderer->draw(frame, s);
    if (j == 0 && first_fixes_range) renderer->draw(frame, s);
    if (in_trail) trails->remember(frame);
  }
  throw std::logic_error("draw_still: the frame was not reached");
}

int write_still(const RenderOptions& options, Refilm& r) {
  const Stopwatch clock;
  const double time = *options.still * r.scene.units.time;
  const std::size_t k = nearest_frame(r.scene, time, r.frames.size());
  const render::Image image = draw_still(r, k);
  render::save_png(*options.png, image);
  fmt::print("sphlab: wrote {} ({}x{}, frame {} of {} at t = {:.4g} {}) in {:.2f} s\n",
             options.png->string(), image.width, image.height, k, r.frames.size(),
             (r.scene.start_time + k * r.scene.output_interval) / r.scene.units.time,
             r.scene.units.time_name, clock.seconds());
  return 0;
}

int write_movie(const RenderOptions& options, Refilm& r) {
  const RunFolder owned(options.out.value_or(options.run / "rerender"));
  const fs::path& folder = owned.path();
  render::MovieSettings movie;
  movie.render = r.settings;
  movie.video.width = r.settings.width;
  movie.video.height = r.settings.height;
  movie.video.fps = r.scene.fps;
  movie.video.output = folder / (r.scene.file.stem().string() + ".mp4");
  if (r.scene.render.write_frames) movie.frame_folder = folder / "frames";
  const std::unique_ptr<render::MovieSink> pipeline = render::open_movie(movie);

  ProgressDisplay display(r.scene.units);
  const Stopwatch clock;
  double reading = 0;
  const std::size_t total = r.frames.size();
  for (std::size_t k = 0; k < total; ++k) {
    const Stopwatch read_clock;
    io::FrameRecord record = k == 0 ? std::move(r.first) : io::read_frame(r.frames[k]);
    reading += read_clock.seconds();
    const double time = record.view.time;
    pipeline->submit(r.views.refilm(std::move(record), r.new_camera));
    const double wall = clock.seconds();
    display.show(fmt::format("frame {} / {}  t = {:.4g} {}  wall {}  ETA {}", k + 1, total,
                             time / r.scene.units.time, r.scene.units.time_name,
                             format_clock(wall), format_clock(wall * (total - k - 1) / (k + 1))),
                 wall, k + 1 == total);
  }
  pipeline->finish();
  display.finish();
  const render::PipelineStats stats = pipeline->stats();
  fmt::print("sphlab: wrote {} ({} frames, {:.1f} s at {} fps) from {}'s frame data in {:.1f} s\n"
             "  reading {:.1f} s, render {:.1f} frames/s, encode {:.1f} frames/s\n",
             movie.video.output.string(), stats.frames_done, stats.frames_done / double(r.scene.fps),
             r.scene.fps, options.run.string(), clock.seconds(), reading,
             stats.frames_done / std::max(stats.render_seconds, 1e-9),
             stats.frames_done / std::max(stats.encode_seconds, 1e-9));
  return 0;
}

}  // namespace

int render_command(const RenderOptions& options) {
  try {
    check_presentation_only(options.overrides);
    Refilm refilm(options);
    return options.still ? write_still(options, refilm) : write_movie(options, refilm);
  } catch (const RenderInputError& error) {
    fmt::print(stderr, "sphlab: error: {}\n", error.what());
  } catch (const io::FrameDataError& error) {
    fmt::print(stderr, "sphlab: error: {}\n", error.what());
  } catch (const SceneError& error) {
    fmt::print(stderr, "sphlab: error: {}\n", error.what());
  } catch (const FolderError& error) {
    fmt::print(stderr, "sphlab: error: {}\n", error.what());
  }
  return 2;
}

}  // namespace sphlab::app
