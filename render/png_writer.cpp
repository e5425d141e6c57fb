#include "render/png_writer.hpp"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/partial_file.hpp"

namespace sphlab::render {
namespace {

struct PngError {
  char message[256] = "unknown libpng error";
};

// libpng reports errors through a callback that must not return; it jumps back to the setjmp
// in encode(), so nothing with a destructor may live on the frames in between.
[[noreturn]] void on_png_error(png_structp png, png_const_charp message) {
  auto* error = static_cast<PngError*>(png_get_error_ptr(png));
  std::snprintf(error->message, sizeof error->message, "%s", message);
  png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {}

// Returns false with `error` filled in if libpng fails.
bool encode(std::FILE* file, const Image& image, png_bytep* rows, PngError& error) {
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, on_png_error, on_png_warning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB_ALPHA,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // Movie frames are written often and read rarely: fast compression is the better trade.
  png_set_compression_level(png, 3);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

void write_png(const std::filesystem::path& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4) {
    throw std::runtime_error("cannot write " + path.string() + ": image is not " +
                             std::to_string(image.width) + "x" + std::to_string(image.height) +
                             " RGBA");
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  for (std::size_t y = 0; y < rows.size(); ++y) {
    // libpng only reads the rows, but its API takes them non-const.
    rows[y] =
        const_cast<png_bytep>(image.rgba.data() + y * static_cast<std::size_t>(image.width) * 4);
  }

  PartialFile partial(path);
  std::FILE* file = std::fopen(partial.path().c_str(), "wb");
  if (file == nullptr) {
    throw std::runtime_error("cannot write " + path.string() + ": cannot create " +
                             partial.path().string() + ": " + std::strerror(errno));
  }
  PngError error;
  const bool encoded = encode(file, image, rows.data(), error);
  const bool closed = std::fclose(file) == 0;  // a full disc may only show up here
  if (!encoded || !closed) {
    throw std::runtime_error("cannot write " + path.string() + ": " +
                             (encoded ? "closing the file failed" : error.message));
  }
  partial.publish();
}

}  // namespace sphlab::render
