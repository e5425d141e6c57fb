#include "sim/app/export_command.hpp"

#include <fmt/format.h>

#include "common/partial_file.hpp"
#include "sim/io/export.hpp"
#include "sim/io/snapshot.hpp"

namespace sphlab::app {

int export_command(const ExportOptions& options) {
  io::Snapshot snapshot;
  try {
    snapshot = io::read_snapshot(options.snapshot);
  } catch (const io::SnapshotError& error) {
    fmt::print(stderr, "sphlab: error: {}\n", error.what());
    return 2;
  }
  const bool gadget = options.format == "gadget";
  std::filesystem::path out = options.out.value_or(
      std::filesystem::path(options.snapshot).replace_extension(gadget ? ".gadget" : ".csv"));
  write_file_atomically(out, gadget ? io::gadget_format1(snapshot) : io::csv_table(snapshot));
  fmt::print("sphlab: wrote {} ({}, {} gas particles and {} point masses at t = {:g} s)\n",
             out.string(), gadget ? "GADGET format 1" : "CSV", snapshot.gas.size(),
             snapshot.points.size(), snapshot.time);
  return 0;
}

}  // namespace sphlab::app
