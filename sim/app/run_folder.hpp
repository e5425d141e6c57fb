// The output folder of one `sphlab run`, owned for the whole run. Two runs writing the same
// folder would overwrite each other's movie, diagnostics and steps.log with a mixture of both, and
// each would still report success; so a run takes an advisory lock (flock) on DIR/.sphlab.lock,
// which names its holder, and a second run into a held folder is refused at once. The kernel
// drops the lock when its process ends in any way, so a killed run never blocks the next one.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace sphlab::app {

// A folder that cannot be used for a run's outputs: bad input (exit status 2).
class FolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RunFolder {
 public:
  // The lock file's name inside the folder.
  static constexpr const char* lock_name = ".sphlab.lock";

  // Creates `folder` (and missing parents) and locks it. Throws FolderError with one sentence
  // naming the folder: an empty name, something in the way that is not a folder, a folder that
  // cannot be created or locked, or one held by another run (its pid, host and start time).
  // Once locked, removes the partial files a killed run left in it (common/partial_file.hpp).
  explicit RunFolder(std::filesystem::path folder);
  // Releases the lock and removes its file, then the folders this run created if they hold no
  // files (a run that failed before writing anything leaves nothing behind).
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  const std::filesystem::path& path() const { return folder_; }

 private:
  void release();
  void remove_stale_partials() const;

  std::filesystem::path folder_;
  std::vector<std::filesystem::path> created_;  // outermost first
  int lock_fd_ = -1;
};

}  // namespace sphlab::app
