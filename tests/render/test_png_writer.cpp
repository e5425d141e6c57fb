#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "media_readers.hpp"
#include "common/partial_file.hpp"
#include "render/png_writer.hpp"
#include "scratch_folder.hpp"

namespace sphlab::render {
namespace {

Image random_image(int width, int height) {
  std::mt19937 random(7);
  std::uniform_int_distribution<int> byte(0, 255);
  Image image{width, height,
              std::vector<std::uint8_t>(static_cast<std::size_t>(width) * height * 4)};
  for (auto& value : image.rgba) value = static_cast<std::uint8_t>(byte(random));
  return image;
}

TEST(PngWriter, WrittenFileReadsBackWithTheSamePixels) {
  const testing::ScratchFolder folder;
  const Image image = random_image(37, 23);  // odd sizes: no row padding assumptions
  const auto path = folder / "picture.png";
  write_png(path, image);

  const Image read = testing::read_png(path);
  EXPECT_EQ(read.width, image.width);
  EXPECT_EQ(read.height, image.height);
  EXPECT_EQ(read.rgba, image.rgba);
  EXPECT_EQ(folder.file_count(), 1u) << "the partial file should have been renamed away";
}

TEST(PngWriter, OverwritesAnExistingFileWhole) {
  const testing::ScratchFolder folder;
  const auto path = folder / "picture.png";
  write_png(path, random_image(64, 64));
  const Image smaller = random_image(8, 4);
  write_png(path, smaller);
  EXPECT_EQ(testing::read_png(path).rgba, smaller.rgba);
}

TEST(PngWriter, UnwritablePathThrowsNamingIt) {
  const testing::ScratchFolder folder;
  const auto path = folder / "missing-folder" / "picture.png";
  try {
    write_png(path, random_image(4, 4));
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos) << error.what();
  }
}

TEST(PngWriter, FailedWriteLeavesNoPartialFile) {
  const testing::ScratchFolder folder;
  const auto path = folder / "picture.png";
  std::filesystem::create_directory(path);  // a folder in the way: the final rename must fail
  EXPECT_THROW(write_png(path, random_image(4, 4)), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(partial_path_for(path)));
}

}  // namespace
}  // namespace sphlab::render
