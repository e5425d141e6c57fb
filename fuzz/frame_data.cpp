// Fuzz target: the frame-data reader (sphlab::io::read_frame) that `sphlab render` and a resumed
// run film from. The input is a frame file's bytes. HDF5 refuses most damage itself; the target
// asserts that our code never crashes on what HDF5 lets through and that every rejection is a
// FrameDataError naming the file on one line.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz/fuzz_support.hpp"
#include "sim/io/frame_data.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sphlab;
  const std::filesystem::path file = fuzz::scratch_folder() / "frame_00000.hdf5";
  fuzz::write_bytes(file, std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    const io::FrameRecord record = io::read_frame(file);
    const std::size_t n = record.view.size();
    if (record.view.position.size() != 3 * n || record.density.size() != n)
      fuzz::finding("an accepted frame whose arrays differ in length");
  } catch (const io::FrameDataError& error) {
    fuzz::expect_clear_message(error.what(), file.string());
  }
  return 0;
}
