// The plugin's side of media.hpp: the renderer, encoder, PNG writer and render bench behind
// the interfaces the program calls. Built as libsphlab_media.so with everything it uses of
// render/ and common/ compiled in, hidden but for its one entry point.
#include "render/media.hpp"

#include <utility>

#include "render/movie_pipeline.hpp"
#include "render/particle_renderer.hpp"
#include "render/png_writer.hpp"
#include "render/video_encoder.hpp"

namespace sphlab::render {

namespace {

class PipelineSink final : public MovieSink {
 public:
  explicit PipelineSink(MovieSettings settings) : pipeline_(std::move(settings)) {}
  void submit(FrameView frame) override { pipeline_.submit(std::move(frame)); }
  void finish() override { pipeline_.finish(); }
  PipelineStats stats() const override { return pipeline_.stats(); }

 private:
  MoviePipeline pipeline_;
};

class RendererDrawer final : public FrameDrawer {
 public:
  RendererDrawer(int width, int height) : renderer_(width, height) {}
  Image draw(const FrameView& frame, const RenderSettings& settings) override {
    return renderer_.draw(frame, settings);
  }
  Image draw(const FrameView& frame, const RenderSettings& settings,
             const TrailHistory& trails) override {
    return renderer_.draw(frame, settings, trails);
  }

 private:
  ParticleRenderer renderer_;
};

class VideoFrameEncoder final : public FrameEncoder {
 public:
  explicit VideoFrameEncoder(VideoSettings settings) : encoder_(std::move(settings)) {}
  void write_frame(const Image& image) override { encoder_.write_frame(image); }
  void finish() override { encoder_.finish(); }

 private:
  VideoEncoder encoder_;
};

const MediaApi api{
    media_abi,
    media_layout(),
    [](MovieSettings settings) -> std::unique_ptr<MovieSink> {
      return std::make_unique<PipelineSink>(std::move(settings));
    },
    [](int width, int height) -> std::unique_ptr<FrameDrawer> {
      return std::make_unique<RendererDrawer>(width, height);
    },
    [](VideoSettings settings) -> std::unique_ptr<FrameEncoder> {
      return std::make_unique<VideoFrameEncoder>(std::move(settings));
    },
    [](const std::filesystem::path& path, const Image& image) { write_png(path, image); },
    [](const RenderBenchOptions& options) { return bench_render(options); },
};

}  // namespace

}  // namespace sphlab::render

extern "C" __attribute__((visibility("default"))) const sphlab::render::MediaApi* sphlab_media() {
  return &sphlab::render::api;
}
