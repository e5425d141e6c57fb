#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace sphlab::app {

struct ExportOptions {
  std::filesystem::path snapshot;
  std::string format;                        // "gadget" or "csv"
  std::optional<std::filesystem::path> out;  // default: the snapshot's name with .gadget / .csv
};

// `sphlab export`: converts a snapshot that `sphlab run` wrote to GADGET format 1 (for SPLASH)
// or CSV. Exit 0 on success, 2 when the snapshot cannot be read (the message names the file
// and what was wrong), 1 on other errors (the output cannot be written).
int export_command(const ExportOptions& options);

}  // namespace sphlab::app
