// Drawing and encoding as the program reaches them: through a plugin, libsphlab_media.so beside
// the program, that holds the OSMesa renderer, the libav encoder, the PNG writer and the render
// bench, and is loaded the first time one of them is asked for.
//
// Why a plugin: OSMesa (with LLVM's llvmpipe) and libav bring about 140 shared libraries with
// them, and loading and relocating those is most of what it costs to start the program. Every
// command that draws nothing (a scene refused as bad input, `--help`, `validate`, `export`,
// a benchmark of the physics) would pay it at every start; scripts and the robustness tests
// start the program many hundreds of times. The plugin is built with the program (the target
// sphlab depends on it) and its interface is checked when it is loaded.
#pragma once

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <memory>

#include "render/bench.hpp"
#include "render/frame.hpp"
#include "render/movie_pipeline.hpp"
#include "render/trails.hpp"
#include "render/video_encoder.hpp"

namespace sphlab::render {

// A MoviePipeline (movie_pipeline.hpp): its worker thread renders and encodes what is submitted.
// Destroyed without finish(), it leaves no partial movie.
class MovieSink {
 public:
  virtual ~MovieSink() = default;
  virtual void submit(FrameView frame) = 0;
  virtual void finish() = 0;
  virtual PipelineStats stats() const = 0;
};

// A ParticleRenderer (particle_renderer.hpp): used on the thread that made it.
class FrameDrawer {
 public:
  virtual ~FrameDrawer() = default;
  virtual Image draw(const FrameView& frame, const RenderSettings& settings) = 0;
  virtual Image draw(const FrameView& frame, const RenderSettings& settings,
                     const TrailHistory& trails) = 0;
};

// A VideoEncoder (video_encoder.hpp).
class FrameEncoder {
 public:
  virtual ~FrameEncoder() = default;
  virtual void write_frame(const Image& image) = 0;
  virtual void finish() = 0;
};

// The sizes of the types that cross between the program and the plugin, folded into one
// number: a plugin built from other sources is refused when they differ.
constexpr std::uint64_t media_layout() {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (const std::size_t size :
       {sizeof(MovieSettings), sizeof(VideoSettings), sizeof(RenderSettings), sizeof(FrameView),
        sizeof(Image), sizeof(PipelineStats), sizeof(TrailHistory), sizeof(RenderBenchOptions),
        sizeof(RenderBenchResult)})
    h = (h ^ size) * 1099511628211ull;
  return h;
}

// What the plugin exports, one entry, `sphlab_media` (below): factories for the classes above.
// A change to this struct or to what its functions mean must change media_abi, so that a plugin
// built from other sources is refused, not trusted (a change of the types' sizes is caught by
// media_layout).
struct MediaApi {
  int abi;
  std::uint64_t layout;
  std::unique_ptr<MovieSink> (*movie)(MovieSettings settings);
  std::unique_ptr<FrameDrawer> (*renderer)(int width, int height);
  std::unique_ptr<FrameEncoder> (*encoder)(VideoSettings settings);
  void (*write_png)(const std::filesystem::path& path, const Image& image);
  RenderBenchResult (*bench)(const RenderBenchOptions& options);
};

inline constexpr int media_abi = 1;
inline constexpr const char* media_entry = "sphlab_media";
inline constexpr const char* media_file = "libsphlab_media.so";

// The plugin's entry points, loaded on first use from the program's own folder. Throws
// std::runtime_error naming the file and the loader's message if it cannot be loaded or is not
// this build's (a failure of the renderer: exit status 1).
const MediaApi& media();

inline std::unique_ptr<MovieSink> open_movie(MovieSettings settings) {
  return media().movie(std::move(settings));
}
inline std::unique_ptr<FrameDrawer> open_renderer(int width, int height) {
  return media().renderer(width, height);
}
inline std::unique_ptr<FrameEncoder> open_encoder(VideoSettings settings) {
  return media().encoder(std::move(settings));
}
inline void save_png(const std::filesystem::path& path, const Image& image) {
  media().write_png(path, image);
}
inline RenderBenchResult run_render_bench(const RenderBenchOptions& options) {
  return media().bench(options);
}

}  // namespace sphlab::render
