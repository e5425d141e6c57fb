// H.264 MP4 movies written in-process with libavcodec/libavformat.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>

#include "render/frame.hpp"
#include "common/partial_file.hpp"

namespace sphlab::render {

struct VideoSettings {
  std::filesystem::path output;
  int width = 1280;  // both even: 4:2:0 chroma is subsampled in pairs
  int height = 720;
  int fps = 30;
  int crf = 20;  // x264 constant rate factor: lower is better and bigger
  // x264 speed/size trade-off: particle scenes encode several times faster with "veryfast" than
  // with x264's default "medium", at a similar size for the same crf (README, "Render bench").
  std::string preset = "veryfast";
};

// Encodes Images (RGBA, the settings' size) into an MP4 that browsers and presentation
// software play: H.264 High profile with a level chosen for the size and rate, yuv420p with
// BT.709 limited-range colour, tagged as such, and the index (moov) at the front of the file.
//
// The movie is written to `.<name>.<pid>.partial` beside `output` and renamed in finish();
// destroying the encoder without finish() deletes the partial file. Errors throw
// std::runtime_error naming the file and libav's message. Not thread-safe: use from one thread
// at a time.
class VideoEncoder {
 public:
  // Throws std::invalid_argument for odd or non-positive sizes or a non-positive fps.
  explicit VideoEncoder(VideoSettings settings);
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  void write_frame(const Image& image);
  // Flushes the encoder, completes the MP4 and renames it onto `output`.
  void finish();

  std::size_t frames_written() const { return frames_written_; }

 private:
  struct Libav;

  void write_ready_packets();

  VideoSettings settings_;
  PartialFile partial_;  // destroyed after av_ has closed the file, removing it if unfinished
  std::unique_ptr<Libav> av_;
  std::size_t frames_written_ = 0;
  bool finished_ = false;
};

}  // namespace sphlab::render
