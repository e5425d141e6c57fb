// Fuzz target: the HDF5 snapshot reader (sphlab::io::read_snapshot) and the exports of
// `sphlab export` that take what it read. The input is the snapshot file's bytes. HDF5 itself
// refuses most damage; what the target asserts is that our code never crashes on what HDF5 lets
// through and that every rejection is a SnapshotError naming the file on one line.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz/fuzz_support.hpp"
#include "sim/io/export.hpp"
#include "sim/io/snapshot.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sphlab;
  const std::filesystem::path file = fuzz::scratch_folder() / "snapshot.hdf5";
  fuzz::write_bytes(file, std::string_view(reinterpret_cast<const char*>(data), size));
  io::Snapshot snapshot;
  try {
    snapshot = io::read_snapshot(file);
  } catch (const io::SnapshotError& error) {
    fuzz::expect_clear_message(error.what(), file.string());
    return 0;
  }
  io::gadget_format1(snapshot);
  io::csv_table(snapshot);
  return 0;
}
