#pragma once

#include <cstdio>
#include <filesystem>
#include <string_view>

namespace sphlab {

// A text output written under a temporary name (.NAME.partial beside it) and renamed to its
// own name by commit(), so a reader never sees half a file; destroyed without commit(), it
// removes the temporary. The run's diagnostics.csv and steps.log are written through it.
class PartialTextFile {
 public:
  // Opens the temporary and writes `header`; throws naming the file if it cannot.
  PartialTextFile(std::filesystem::path path, std::string_view header);
  ~PartialTextFile();
  PartialTextFile(const PartialTextFile&) = delete;
  PartialTextFile& operator=(const PartialTextFile&) = delete;

  std::FILE* get() const { return file_; }
  void commit();

 private:
  std::filesystem::path path_, temporary_;
  std::FILE* file_ = nullptr;
};

}  // namespace sphlab
