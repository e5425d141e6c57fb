// Fuzz target: the checkpoint reader (sphlab::io::read_checkpoint) behind its checksum. The input
// is a checkpoint's payload, the named fields; the target seals it (header and checksum), since
// a mutated file would otherwise be refused by its checksum before the fields are parsed. Every
// rejection must be a CheckpointError naming the file on one line, never a crash or an
// allocation the input does not hold; a state it accepts must have consistent arrays.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz/fuzz_support.hpp"
#include "sim/io/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sphlab;
  const std::filesystem::path file = fuzz::scratch_folder() / "checkpoint.sphlab";
  fuzz::write_bytes(file, io::sealed_checkpoint(
                              std::string_view(reinterpret_cast<const char*>(data), size)));
  try {
    const io::Checkpoint c = io::read_checkpoint(file);
    if (c.gas.velocity.size() != c.gas.size() || c.gas.time_bin.size() != c.gas.size())
      fuzz::finding("an accepted checkpoint whose arrays differ in length");
  } catch (const io::CheckpointError& error) {
    fuzz::expect_clear_message(error.what(), file.string());
  }
  return 0;
}
