#include "sim/run/partial_text_file.hpp"

#include <cerrno>
#include <stdexcept>
#include <string>
#include <system_error>

namespace sphlab {

PartialTextFile::PartialTextFile(std::filesystem::path path, std::string_view header)
    : path_(std::move(path)) {
  temporary_ = path_;
  temporary_.replace_filename(std::string(".").append(path_.filename().string()).append(".partial"));
  file_ = std::fopen(temporary_.c_str(), "w");
  if (file_ == nullptr)
    throw std::runtime_error("cannot write " + temporary_.string() + ": " +
                             std::error_code(errno, std::generic_category()).message());
  std::fwrite(header.data(), 1, header.size(), file_);
}

PartialTextFile::~PartialTextFile() {
  if (file_ != nullptr) {
    std::fclose(file_);
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
  }
}

void PartialTextFile::commit() {
  if (file_ == nullptr) return;
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok) throw std::runtime_error("cannot finish writing " + temporary_.string());
  std::filesystem::rename(temporary_, path_);
}

}  // namespace sphlab
