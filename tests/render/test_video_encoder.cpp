#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "media_readers.hpp"
#include "common/partial_file.hpp"
#include "render/video_encoder.hpp"
#include "scratch_folder.hpp"

namespace sphlab::render {
namespace {

Image flat_image(int width, int height, std::array<std::uint8_t, 3> rgb) {
  Image image{width, height,
              std::vector<std::uint8_t>(static_cast<std::size_t>(width) * height * 4)};
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
    image.rgba[i] = rgb[0];
    image.rgba[i + 1] = rgb[1];
    image.rgba[i + 2] = rgb[2];
    image.rgba[i + 3] = 255;
  }
  return image;
}

// A diagonal gradient that slides with the frame number, so frames differ like real motion.
Image moving_gradient(int width, int height, int frame) {
  Image image = flat_image(width, height, {0, 0, 0});
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = image.rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
      p[0] = static_cast<std::uint8_t>(x + 3 * frame);
      p[1] = static_cast<std::uint8_t>(y + 2 * frame);
      p[2] = static_cast<std::uint8_t>(x + y);
    }
  }
  return image;
}

VideoSettings settings_for(const std::filesystem::path& output, int width = 320, int height = 240) {
  VideoSettings settings;
  settings.output = output;
  settings.width = width;
  settings.height = height;
  return settings;
}

void write_movie(const VideoSettings& settings, int frames) {
  VideoEncoder encoder(settings);
  for (int i = 0; i < frames; ++i)
    encoder.write_frame(moving_gradient(settings.width, settings.height, i));
  encoder.finish();
}

TEST(VideoEncoder, Mp4HasThePromisedStreamProperties) {
  const testing::ScratchFolder folder;
  const auto path = folder / "movie.mp4";
  write_movie(settings_for(path), 45);

  const testing::DecodedVideo video = testing::decode_video(path);
  EXPECT_EQ(video.codec, "h264");
  EXPECT_EQ(video.profile, "High");
  EXPECT_EQ(video.width, 320);
  EXPECT_EQ(video.height, 240);
  EXPECT_EQ(video.pixel_format, "yuv420p");
  EXPECT_EQ(video.primaries, "bt709");
  EXPECT_EQ(video.transfer, "bt709");
  EXPECT_EQ(video.colorspace, "bt709");
  EXPECT_EQ(video.range, "tv");
  EXPECT_EQ(video.stream_frame_count, 45);
  EXPECT_EQ(video.frames.size(), 45u);
  // 30/1 is exact in the container's rational frame rate.
  EXPECT_DOUBLE_EQ(video.frame_rate, 30.0);
  // 45 frames of 1/30 s; the stream time base represents that exactly.
  EXPECT_NEAR(video.stream_duration_seconds, 1.5, 1e-9);
}

TEST(VideoEncoder, MoovAtomPrecedesMediaData) {
  const testing::ScratchFolder folder;
  const auto path = folder / "movie.mp4";
  write_movie(settings_for(path), 10);
  const std::vector<std::string> boxes = testing::top_level_boxes(path);
  const auto moov = std::find(boxes.begin(), boxes.end(), "moov");
  const auto mdat = std::find(boxes.begin(), boxes.end(), "mdat");
  ASSERT_NE(moov, boxes.end());
  ASSERT_NE(mdat, boxes.end());
  EXPECT_LT(moov - boxes.begin(), mdat - boxes.begin());
}

TEST(VideoEncoder, ColoursAreConvertedWithBt709LimitedRange) {
  const testing::ScratchFolder folder;
  const auto path = folder / "colours.mp4";
  const VideoSettings settings = settings_for(path, 64, 64);
  const std::array<std::array<std::uint8_t, 3>, 4> colours{
      {{255, 0, 0}, {0, 255, 0}, {255, 255, 255}, {0, 0, 0}}};
  {
    VideoEncoder encoder(settings);
    for (const auto& rgb : colours) {
      for (int i = 0; i < 10; ++i) encoder.write_frame(flat_image(64, 64, rgb));
    }
    encoder.finish();
  }
  const testing::DecodedVideo video = testing::decode_video(path);
  ASSERT_EQ(video.frames.size(), 40u);
  // Y = 16 + 219 (Kr R + Kg G + Kb B), Cb/Cr = 128 + 224 (...) with BT.709's Kr = 0.2126,
  // Kb = 0.0722. (BT.601 would give red Y = 81 and green Y = 145; full range red Y = 54.)
  struct Expected {
    int y, cb, cr;
  };
  const std::array<Expected, 4> expected{
      {{63, 102, 240}, {173, 42, 26}, {235, 128, 128}, {16, 128, 128}}};
  for (std::size_t c = 0; c < colours.size(); ++c) {
    const testing::YuvFrame& frame = video.frames[10 * c + 5];
    // H.264 quantisation of a flat frame at crf 20 moves values by a level or two.
    EXPECT_NEAR(frame.luma(32, 32), expected[c].y, 2) << "colour " << c;
    EXPECT_NEAR(frame.cb(32, 32), expected[c].cb, 2) << "colour " << c;
    EXPECT_NEAR(frame.cr(32, 32), expected[c].cr, 2) << "colour " << c;
  }
}

TEST(VideoEncoder, OddSizesAreRefusedClearly) {
  const testing::ScratchFolder folder;
  for (const auto& [width, height] : {std::pair{321, 240}, std::pair{320, 241}}) {
    try {
      VideoEncoder encoder(settings_for(folder / "odd.mp4", width, height));
      FAIL() << "expected std::invalid_argument for " << width << "x" << height;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("even"), std::string::npos) << error.what();
    }
  }
  EXPECT_EQ(folder.file_count(), 0u);
}

TEST(VideoEncoder, DestroyedWithoutFinishLeavesNoFile) {
  const testing::ScratchFolder folder;
  const auto path = folder / "abandoned.mp4";
  {
    VideoEncoder encoder(settings_for(path));
    for (int i = 0; i < 5; ++i) encoder.write_frame(moving_gradient(320, 240, i));
    EXPECT_EQ(encoder.frames_written(), 5u);
    EXPECT_FALSE(std::filesystem::exists(path)) << "the movie appears only once finished";
    EXPECT_TRUE(std::filesystem::exists(partial_path_for(path)));
  }
  EXPECT_EQ(folder.file_count(), 0u);
}

TEST(VideoEncoder, UnwritablePathThrowsNamingFileAndReason) {
  const testing::ScratchFolder folder;
  const auto path = folder / "missing-folder" / "movie.mp4";
  try {
    VideoEncoder encoder(settings_for(path));
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;
  }
}

TEST(VideoEncoder, FrameOfTheWrongSizeIsRefused) {
  const testing::ScratchFolder folder;
  VideoEncoder encoder(settings_for(folder / "movie.mp4"));
  EXPECT_THROW(encoder.write_frame(flat_image(160, 120, {0, 0, 0})), std::invalid_argument);
}

}  // namespace
}  // namespace sphlab::render
