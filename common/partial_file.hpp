// Files are written under a temporary name beside their destination and renamed when complete,
// so a reader (or a crash) never sees half a picture, movie, table or cache entry.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace sphlab {

// `dir/name` → `dir/.name.<pid>.partial`: hidden, ignored by the repository's .gitignore, and
// this process's own, so that two processes writing the same destination (two runs sharing a
// relax cache, say) never write into each other's temporary; the last rename wins whole.
std::filesystem::path partial_path_for(const std::filesystem::path& destination);

// Owns the partial file for one destination: removes it when destroyed unless published.
class PartialFile {
 public:
  explicit PartialFile(std::filesystem::path destination);
  ~PartialFile();
  PartialFile(const PartialFile&) = delete;
  PartialFile& operator=(const PartialFile&) = delete;

  const std::filesystem::path& path() const { return partial_; }
  const std::filesystem::path& destination() const { return destination_; }

  // Renames the finished partial file onto the destination; throws std::runtime_error naming
  // both paths on failure (the partial file is then still removed on destruction).
  void publish();

 private:
  std::filesystem::path destination_;
  std::filesystem::path partial_;
  bool published_ = false;
};

// A text file written through a PartialFile as it goes (the run's diagnostics.csv and
// steps.log): commit() closes and renames it; destroyed without commit(), nothing is left.
class PartialTextFile {
 public:
  // Opens the temporary and writes `header`; throws naming the file if it cannot.
  PartialTextFile(std::filesystem::path destination, std::string_view header);
  ~PartialTextFile();
  PartialTextFile(const PartialTextFile&) = delete;
  PartialTextFile& operator=(const PartialTextFile&) = delete;

  std::FILE* get() const { return file_; }
  // Everything written so far (flushed first): what a checkpoint keeps of the file, to start
  // the file of a resumed run with. Throws std::runtime_error naming the file if a write failed.
  std::string text_so_far();
  // Flushes the file to the disk and renames it; throws std::runtime_error naming the file and
  // the reason if any write failed (a full disk), and the partial file is then removed.
  void commit();

 private:
  PartialFile partial_;
  std::FILE* file_ = nullptr;
};

// Writes `contents` to `destination` through a partial file, flushed to the disk before the
// rename; throws std::runtime_error naming the file on failure, leaving nothing behind.
void write_file_atomically(const std::filesystem::path& destination, std::string_view contents);

}  // namespace sphlab
