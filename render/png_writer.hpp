// Saving an Image as an 8-bit RGBA PNG.
#pragma once

#include <filesystem>

#include "render/frame.hpp"

namespace sphlab::render {

// Writes `.<name>.<pid>.partial` beside `path` and renames it onto `path` once complete, so
// `path` is either absent, its old contents, or the whole new picture. Throws std::runtime_error
// naming the path on any failure (and removes the partial file).
void write_png(const std::filesystem::path& path, const Image& image);

}  // namespace sphlab::render
