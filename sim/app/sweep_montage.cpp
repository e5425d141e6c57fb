#include "sim/app/sweep_montage.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <future>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/stopwatch.hpp"
#include "render/media.hpp"
#include "sim/app/frame_view.hpp"
#include "sim/io/frame_data.hpp"
#include "sim/scene/scene.hpp"

namespace sphlab::app {

namespace {

namespace fs = std::filesystem;

// One tile: a member's stored frames and what redraws them as its run drew them.
struct Tile {
  std::string title;
  std::vector<fs::path> frames;
  std::unique_ptr<Scene> scene;  // FrameViews keeps a reference to it
  std::unique_ptr<FrameViews> views;
  double start_time = 0, interval = 0, time_unit = 1;
};

Tile tile_of(const fs::path& sweep_folder, const nlohmann::json& member) {
  Tile tile;
  tile.title = member.value("label", std::string("member"));
  const std::string state = member.value("state", "");
  if (state == "failed")
    tile.title +=
        ": failed" + (member.contains("message")
                          ? " (" + member["message"].get<std::string>().substr(0, 60) + ")"
                          : std::string());
  const fs::path run = sweep_folder / member.value("folder", std::string());
  tile.frames = io::list_frames(run);
  if (tile.frames.empty()) return tile;
  const io::FrameDataRun record = io::read_run_record(run);
  tile.scene = std::make_unique<Scene>(load_scene_text(record.scene_file, record.scene_toml, {}));
  tile.views = std::make_unique<FrameViews>(*tile.scene);
  tile.start_time = tile.scene->start_time;
  tile.interval = tile.scene->output_interval;
  tile.time_unit = tile.scene->units.time;
  return tile;
}

void blit(const render::Image& tile, render::Image& into, int x0, int y0) {
  for (int y = 0; y < tile.height; ++y)
    std::memcpy(&into.rgba[(static_cast<std::size_t>(y0 + y) * into.width + x0) * 4],
                &tile.rgba[static_cast<std::size_t>(y) * tile.width * 4],
                static_cast<std::size_t>(tile.width) * 4);
}

}  // namespace

MontageResult write_montage(const fs::path& sweep_folder, const nlohmann::json& manifest,
                            std::optional<double> still_time) {
  const Stopwatch clock;
  std::vector<Tile> tiles;
  for (const auto& member : manifest["members"]) tiles.push_back(tile_of(sweep_folder, member));
  const auto first =
      std::find_if(tiles.begin(), tiles.end(), [](const Tile& t) { return !t.frames.empty(); });
  if (first == tiles.end())
    throw std::runtime_error(
        fmt::format("{}: no member has frame data to film a montage from", sweep_folder.string()));
  const fs::path first_run =
      sweep_folder / manifest["members"][first - tiles.begin()]["folder"].get<std::string>();
  const io::FrameDataRun reference = io::read_run_record(first_run);

  MontageResult result;
  const int n = static_cast<int>(tiles.size());
  result.columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  result.rows = (n + result.columns - 1) / result.columns;
  // Even tile sizes: the whole picture is then even too, as H.264's 4:2:0 needs.
  const int tile_width = reference.settings.width / result.columns / 2 * 2;
  const int tile_height = reference.settings.height / result.rows / 2 * 2;
  result.width = tile_width * result.columns;
  result.height = tile_height * result.rows;

  // Every tile with the first member's colour scale, so that colours compare between tiles; its
  // overlays but the colour bar and scale bar, which would crowd a small tile.
  render::RenderSettings settings = reference.settings;
  settings.width = tile_width;
  settings.height = tile_height;
  settings.overlay.colour_bar = false;
  settings.overlay.scale_bar = false;
  settings.trail_frames = 0;  // trails need every tile's history; the montage is for comparing
  const std::unique_ptr<render::FrameDrawer> renderer =
      render::open_renderer(tile_width, tile_height);

  std::size_t frame_count = 0;
  for (const Tile& t : tiles) frame_count = std::max(frame_count, t.frames.size());
  const Tile& clock_tile = *first;
  std::size_t still = frame_count - 1;
  if (still_time) {
    const double k = std::round((*still_time * clock_tile.time_unit - clock_tile.start_time) /
                                clock_tile.interval);
    still = static_cast<std::size_t>(std::clamp(k, 0.0, static_cast<double>(frame_count - 1)));
  }

  render::VideoSettings video;
  video.output = sweep_folder / "sweep.mp4";
  video.width = result.width;
  video.height = result.height;
  video.fps = reference.fps;
  const std::unique_ptr<render::FrameEncoder> encoder = render::open_encoder(video);
  // Three stages on their own threads, one frame apart: reading and re-filming frame k + 1's
  // frame data, drawing frame k, encoding frame k - 1. Each stage is serial in itself (the
  // frame-data reader's HDF5 is used by one thread at a time, the renderer's context by this
  // one, the encoder's by one task at a time), so the montage is as it was, only sooner.
  const auto views_of = [&](std::size_t k) {
    std::vector<render::FrameView> views(tiles.size());
    for (std::size_t i = 0; i < tiles.size(); ++i) {
      Tile& t = tiles[i];
      if (!t.frames.empty())
        views[i] =
            t.views->refilm(io::read_frame(t.frames[std::min(k, t.frames.size() - 1)]), false);
      else
        views[i].camera = render::Camera{};
    }
    return views;
  };
  const auto blank = [&] {
    return render::Image{
        result.width, result.height,
        std::vector<std::uint8_t>(static_cast<std::size_t>(result.width) * result.height * 4)};
  };
  render::Image pictures[2] = {blank(), blank()};
  std::future<std::vector<render::FrameView>> next_views =
      std::async(std::launch::async, views_of, std::size_t{0});
  std::future<void> encoding;
  for (std::size_t k = 0; k < frame_count; ++k) {
    const std::vector<render::FrameView> views = next_views.get();
    if (k + 1 < frame_count) next_views = std::async(std::launch::async, views_of, k + 1);
    // The other picture is the one being encoded; this one's encoding ended before that began.
    render::Image& picture = pictures[k % 2];
    std::fill(picture.rgba.begin(), picture.rgba.end(), 0);
    for (int i = 0; i < n; ++i) {
      const Tile& t = tiles[i];
      render::RenderSettings s = settings;
      s.overlay.title = t.title;
      s.overlay.time_label = &t == &clock_tile;  // one time for all: the frames share it
      blit(renderer->draw(views[i], s), picture, (i % result.columns) * tile_width,
           (i / result.columns) * tile_height);
    }
    if (k == still) render::save_png(sweep_folder / "sweep.png", picture);
    if (encoding.valid()) encoding.get();
    encoding =
        std::async(std::launch::async, [&encoder, &picture] { encoder->write_frame(picture); });
  }
  if (encoding.valid()) encoding.get();
  encoder->finish();
  result.frames = static_cast<int>(frame_count);
  result.seconds = clock.seconds();
  return result;
}

}  // namespace sphlab::app
