#include "render/movie_pipeline.hpp"

#include <cstdio>
#include <stdexcept>
#include <string>

#include "common/stopwatch.hpp"
#include "render/particle_renderer.hpp"
#include "render/png_writer.hpp"
#include "render/trails.hpp"

namespace sphlab::render {
namespace {

MovieSettings validated(MovieSettings settings) {
  if (settings.video.width != settings.render.width ||
      settings.video.height != settings.render.height) {
    throw std::invalid_argument(
        "movie video size " + std::to_string(settings.video.width) + "x" +
        std::to_string(settings.video.height) + " differs from render size " +
        std::to_string(settings.render.width) + "x" + std::to_string(settings.render.height));
  }
  if (settings.queue_capacity == 0) throw std::invalid_argument("movie queue capacity is 0");
  return settings;
}

std::filesystem::path frame_file(const std::filesystem::path& folder, std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05zu.png", index);
  return folder / name;
}

}  // namespace

MoviePipeline::MoviePipeline(MovieSettings settings) : settings_(validated(std::move(settings))) {
  std::promise<void> started;
  std::future<void> ready = started.get_future();
  // The worker owns the promise, so its shared state outlives set_value() even though this
  // constructor may return the moment the value is set.
  worker_ = std::thread(
      [this, started = std::move(started)]() mutable { run_worker(std::move(started)); });
  try {
    ready.get();
  } catch (...) {
    worker_.join();
    throw;
  }
}

MoviePipeline::~MoviePipeline() {
  if (!worker_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    cancel_requested_ = true;
  }
  work_available_.notify_all();
  worker_.join();
}

void MoviePipeline::submit(FrameView frame) {
  std::unique_lock lock(mutex_);
  if (finish_requested_) throw std::logic_error("MoviePipeline::submit after finish()");
  rethrow_worker_error();
  if (queue_.size() >= settings_.queue_capacity) {
    const Stopwatch blocked;
    space_available_.wait(
        lock, [&] { return queue_.size() < settings_.queue_capacity || worker_error_ != nullptr; });
    stats_.submit_blocked_seconds += blocked.seconds();
    rethrow_worker_error();
  }
  queue_.push_back(std::move(frame));
  work_available_.notify_one();
}

void MoviePipeline::finish() {
  if (worker_.joinable()) {
    {
      std::lock_guard lock(mutex_);
      finish_requested_ = true;
    }
    work_available_.notify_all();
    worker_.join();
  }
  std::lock_guard lock(mutex_);
  rethrow_worker_error();
}

PipelineStats MoviePipeline::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

void MoviePipeline::run_worker(std::promise<void> started) {
  // Both live and die on this thread: the GL context is bound to it.
  std::optional<ParticleRenderer> renderer;
  std::optional<VideoEncoder> encoder;
  try {
    if (settings_.frame_folder) std::filesystem::create_directories(*settings_.frame_folder);
    renderer.emplace(settings_.render.width, settings_.render.height);
    encoder.emplace(settings_.video);
  } catch (...) {
    started.set_exception(std::current_exception());
    return;
  }
  started.set_value();
  try {
    process_frames(*renderer, *encoder);
  } catch (...) {
    std::lock_guard lock(mutex_);
    worker_error_ = std::current_exception();
    space_available_.notify_all();
  }
}

void MoviePipeline::process_frames(ParticleRenderer& renderer, VideoEncoder& encoder) {
  std::optional<TrailHistory> trails;
  if (settings_.render.trail_frames > 0) trails.emplace(settings_.render.trail_frames);
  FrameView frame;
  for (std::size_t index = 0; take_next(frame); ++index) {
    const Image image = trails ? renderer.draw(frame, settings_.render, *trails)
                               : renderer.draw(frame, settings_.render);
    if (trails) trails->remember(frame);
    double png_seconds = 0;
    if (settings_.frame_folder) {
      const Stopwatch png;
      write_png(frame_file(*settings_.frame_folder, index), image);
      png_seconds = png.seconds();
    }
    const Stopwatch encode;
    encoder.write_frame(image);
    add_frame_stats(renderer.last_draw_seconds(), png_seconds, encode.seconds());
  }
  if (cancelled()) return;  // the encoder's destructor discards the partial movie
  const Stopwatch flush;
  encoder.finish();
  std::lock_guard lock(mutex_);
  stats_.encode_seconds += flush.seconds();
}

bool MoviePipeline::take_next(FrameView& frame) {
  std::unique_lock lock(mutex_);
  work_available_.wait(lock,
                       [&] { return !queue_.empty() || finish_requested_ || cancel_requested_; });
  if (cancel_requested_ || queue_.empty()) return false;
  frame = std::move(queue_.front());
  queue_.pop_front();
  space_available_.notify_one();
  return true;
}

bool MoviePipeline::cancelled() const {
  std::lock_guard lock(mutex_);
  return cancel_requested_;
}

void MoviePipeline::add_frame_stats(double render, double png, double encode) {
  std::lock_guard lock(mutex_);
  ++stats_.frames_done;
  stats_.render_seconds += render;
  stats_.png_seconds += png;
  stats_.encode_seconds += encode;
}

void MoviePipeline::rethrow_worker_error() const {
  if (worker_error_) std::rethrow_exception(worker_error_);
}

}  // namespace sphlab::render
