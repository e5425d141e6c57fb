#include "render/video_encoder.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <array>
#include <mutex>
#include <stdexcept>
#include <string>

#include "common/partial_file.hpp"

namespace sphlab::render {
namespace {

std::string av_error_text(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

// libav logs x264's settings and statistics at info level for every movie. Keep warnings and
// errors only, unless the program has chosen a log level of its own.
void quieten_libav_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (av_log_get_level() == AV_LOG_INFO) av_log_set_level(AV_LOG_WARNING);
  });
}

// H.264 levels from 3.0 up: the smallest whose frame size and macroblock rate fit is the one
// decoders are most likely to accept. (Table A-1 of the H.264 standard.)
int h264_level_for(int width, int height, int fps) {
  struct Level {
    int idc;
    long max_frame_macroblocks;
    long max_macroblocks_per_second;
  };
  constexpr std::array<Level, 8> kLevels{{{30, 1620, 40500},
                                          {31, 3600, 108000},
                                          {32, 5120, 216000},
                                          {41, 8192, 245760},
                                          {42, 8704, 522240},
                                          {50, 22080, 589824},
                                          {51, 36864, 983040},
                                          {52, 36864, 2073600}}};
  const long macroblocks = static_cast<long>((width + 15) / 16) * ((height + 15) / 16);
  for (const Level& level : kLevels) {
    if (macroblocks <= level.max_frame_macroblocks &&
        macroblocks * fps <= level.max_macroblocks_per_second) {
      return level.idc;
    }
  }
  throw std::invalid_argument("video " + std::to_string(width) + "x" + std::to_string(height) +
                              " at " + std::to_string(fps) + " fps exceeds H.264 level 5.2");
}

VideoSettings validated(VideoSettings settings) {
  if (settings.output.empty()) throw std::invalid_argument("video output path is empty");
  if (settings.width <= 0 || settings.height <= 0 || settings.width % 2 != 0 ||
      settings.height % 2 != 0) {
    throw std::invalid_argument(
        "video size must be positive and even (yuv420p halves chroma), "
        "got " +
        std::to_string(settings.width) + "x" + std::to_string(settings.height) + " for " +
        settings.output.string());
  }
  if (settings.fps <= 0) {
    throw std::invalid_argument("video fps must be positive, got " + std::to_string(settings.fps));
  }
  return settings;
}

}  // namespace

struct VideoEncoder::Libav {
  AVCodecContext* codec = nullptr;
  AVFormatContext* format = nullptr;
  AVStream* stream = nullptr;  // owned by `format`
  SwsContext* scaler = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;

  Libav() = default;
  Libav(const Libav&) = delete;
  Libav& operator=(const Libav&) = delete;
  ~Libav() {
    av_packet_free(&packet);
    av_frame_free(&frame);
    sws_freeContext(scaler);
    if (format != nullptr) {
      avio_closep(&format->pb);
      avformat_free_context(format);
    }
    avcodec_free_context(&codec);
  }
};

namespace {

class LibavChecker {
 public:
  explicit LibavChecker(const std::filesystem::path& file) : file_(file) {}
  // Throws std::runtime_error naming the file, the step and libav's message if `result` < 0.
  int operator()(int result, const char* step) const {
    if (result < 0) {
      throw std::runtime_error(file_.string() + ": " + step + " failed: " + av_error_text(result));
    }
    return result;
  }

 private:
  const std::filesystem::path& file_;
};

const AVCodec* find_h264_encoder() {
  const AVCodec* encoder = avcodec_find_encoder_by_name("libx264");
  return encoder != nullptr ? encoder : avcodec_find_encoder(AV_CODEC_ID_H264);
}

}  // namespace

VideoEncoder::VideoEncoder(VideoSettings settings)
    : settings_(validated(std::move(settings))),
      partial_(settings_.output),
      av_(std::make_unique<Libav>()) {
  quieten_libav_once();
  const LibavChecker check(settings_.output);
  const AVCodec* encoder = find_h264_encoder();
  if (encoder == nullptr) {
    throw std::runtime_error(settings_.output.string() + ": libavcodec has no H.264 encoder");
  }

  check(avformat_alloc_output_context2(&av_->format, nullptr, "mp4", partial_.path().c_str()),
        "creating the MP4 muxer");

  av_->codec = avcodec_alloc_context3(encoder);
  if (av_->codec == nullptr) throw std::bad_alloc();
  AVCodecContext& codec = *av_->codec;
  codec.width = settings_.width;
  codec.height = settings_.height;
  codec.time_base = AVRational{1, settings_.fps};
  codec.framerate = AVRational{settings_.fps, 1};
  codec.pix_fmt = AV_PIX_FMT_YUV420P;
  codec.gop_size = 2 * settings_.fps;  // a key frame every 2 s keeps seeking in a lecture snappy
  codec.profile = FF_PROFILE_H264_HIGH;
  codec.level = h264_level_for(settings_.width, settings_.height, settings_.fps);
  codec.color_primaries = AVCOL_PRI_BT709;
  codec.color_trc = AVCOL_TRC_BT709;
  codec.colorspace = AVCOL_SPC_BT709;
  codec.color_range = AVCOL_RANGE_MPEG;
  codec.thread_count = 0;  // let the encoder pick
  if (av_->format->oformat->flags & AVFMT_GLOBALHEADER) {
    codec.flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  }
  // x264's own options; another H.264 encoder ignores what it does not know.
  AVDictionary* options = nullptr;
  av_dict_set(&options, "preset", settings_.preset.c_str(), 0);
  av_dict_set(&options, "crf", std::to_string(settings_.crf).c_str(), 0);
  av_dict_set(&options, "profile", "high", 0);
  const int opened = avcodec_open2(&codec, encoder, &options);
  av_dict_free(&options);
  check(opened, "opening the H.264 encoder");

  av_->stream = avformat_new_stream(av_->format, nullptr);
  if (av_->stream == nullptr) throw std::bad_alloc();
  av_->stream->time_base = codec.time_base;
  av_->stream->avg_frame_rate = codec.framerate;
  check(avcodec_parameters_from_context(av_->stream->codecpar, &codec),
        "copying encoder parameters to the stream");

  check(avio_open(&av_->format->pb, partial_.path().c_str(), AVIO_FLAG_WRITE),
        "opening the output file");
  // faststart: the muxer moves the index (moov) before the media data when it finishes, so
  // players can start before the whole file has arrived.
  AVDictionary* muxer_options = nullptr;
  av_dict_set(&muxer_options, "movflags", "+faststart", 0);
  const int header = avformat_write_header(av_->format, &muxer_options);
  av_dict_free(&muxer_options);
  check(header, "writing the MP4 header");

  av_->frame = av_frame_alloc();
  av_->packet = av_packet_alloc();
  if (av_->frame == nullptr || av_->packet == nullptr) throw std::bad_alloc();
  av_->frame->format = codec.pix_fmt;
  av_->frame->width = codec.width;
  av_->frame->height = codec.height;
  check(av_frame_get_buffer(av_->frame, 0), "allocating a video frame");

  av_->scaler = sws_getContext(settings_.width, settings_.height, AV_PIX_FMT_RGBA, settings_.width,
                               settings_.height, AV_PIX_FMT_YUV420P,
                               SWS_BILINEAR | SWS_ACCURATE_RND, nullptr, nullptr, nullptr);
  if (av_->scaler == nullptr) {
    throw std::runtime_error(settings_.output.string() +
                             ": cannot create the RGBA to yuv420p "
                             "converter");
  }
  // Full-range RGB in; BT.709 coefficients and limited (16-235) range out, matching the tags.
  const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
  if (sws_setColorspaceDetails(av_->scaler, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16) < 0) {
    throw std::runtime_error(settings_.output.string() +
                             ": cannot set BT.709 limited-range conversion");
  }
}

VideoEncoder::~VideoEncoder() = default;

void VideoEncoder::write_frame(const Image& image) {
  if (finished_) throw std::logic_error("VideoEncoder::write_frame after finish()");
  if (image.width != settings_.width || image.height != settings_.height ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4) {
    throw std::invalid_argument(
        "frame " + std::to_string(image.width) + "x" + std::to_string(image.height) +
        " does not fit video " + settings_.output.string() + " of " +
        std::to_string(settings_.width) + "x" + std::to_string(settings_.height));
  }
  const LibavChecker check(settings_.output);
  // The encoder may still hold a reference to the previous frame's buffers.
  check(av_frame_make_writable(av_->frame), "making the video frame writable");
  const std::uint8_t* const source[] = {image.rgba.data()};
  const int source_stride[] = {image.width * 4};
  sws_scale(av_->scaler, source, source_stride, 0, image.height, av_->frame->data,
            av_->frame->linesize);
  av_->frame->pts = static_cast<std::int64_t>(frames_written_);
  check(avcodec_send_frame(av_->codec, av_->frame), "sending a frame to the encoder");
  ++frames_written_;
  write_ready_packets();
}

void VideoEncoder::write_ready_packets() {
  const LibavChecker check(settings_.output);
  AVPacket* packet = av_->packet;
  while (true) {
    const int received = avcodec_receive_packet(av_->codec, packet);
    if (received == AVERROR(EAGAIN) || received == AVERROR_EOF) return;
    check(received, "receiving a packet from the encoder");
    if (packet->duration == 0) packet->duration = 1;  // one frame, in the codec's 1/fps units
    // The muxer chose its own stream time base in avformat_write_header.
    av_packet_rescale_ts(packet, av_->codec->time_base, av_->stream->time_base);
    packet->stream_index = av_->stream->index;
    check(av_interleaved_write_frame(av_->format, packet), "writing a packet");
  }
}

void VideoEncoder::finish() {
  if (finished_) return;
  const LibavChecker check(settings_.output);
  check(avcodec_send_frame(av_->codec, nullptr), "flushing the encoder");
  write_ready_packets();
  check(av_write_trailer(av_->format), "finishing the MP4");
  check(avio_closep(&av_->format->pb), "closing the output file");
  partial_.publish();
  finished_ = true;
}

}  // namespace sphlab::render
