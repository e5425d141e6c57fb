#include "common/partial_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <string>
#include <system_error>

namespace sphlab {

namespace {

std::string errno_message() { return std::error_code(errno, std::generic_category()).message(); }

}  // namespace

std::filesystem::path partial_path_for(const std::filesystem::path& destination) {
  std::string name(".");
  name += destination.filename().string();
  name += '.';
  name += std::to_string(::getpid());
  name += ".partial";
  return destination.parent_path() / name;
}

PartialFile::PartialFile(std::filesystem::path destination)
    : destination_(std::move(destination)), partial_(partial_path_for(destination_)) {}

PartialFile::~PartialFile() {
  if (published_) return;
  std::error_code ignored;  // nothing useful to do if it was never created or is already gone
  std::filesystem::remove(partial_, ignored);
}

void PartialFile::publish() {
  std::error_code error;
  std::filesystem::rename(partial_, destination_, error);
  if (error) {
    throw std::runtime_error("cannot rename " + partial_.string() + " to " + destination_.string() +
                             ": " + error.message());
  }
  published_ = true;
}

PartialTextFile::PartialTextFile(std::filesystem::path destination, std::string_view header)
    : partial_(std::move(destination)) {
  file_ = std::fopen(partial_.path().c_str(), "w");
  if (file_ == nullptr)
    throw std::runtime_error("cannot write " + partial_.path().string() + ": " + errno_message());
  std::fwrite(header.data(), 1, header.size(), file_);
}

std::string PartialTextFile::text_so_far() {
  if (file_ == nullptr || std::ferror(file_) != 0 || std::fflush(file_) != 0)
    throw std::runtime_error("cannot write " + partial_.destination().string() + ": " +
                             (file_ == nullptr ? "already closed" : errno_message()));
  std::FILE* in = std::fopen(partial_.path().c_str(), "rb");
  if (in == nullptr)
    throw std::runtime_error("cannot read back " + partial_.path().string() + ": " + errno_message());
  std::string text;
  char buffer[1 << 16];
  for (std::size_t got; (got = std::fread(buffer, 1, sizeof buffer, in)) > 0;) text.append(buffer, got);
  std::fclose(in);
  return text;
}

PartialTextFile::~PartialTextFile() {
  if (file_ != nullptr) std::fclose(file_);
}

void PartialTextFile::commit() {
  if (file_ == nullptr) return;
  // A write that failed on the way (a full disk) sets the stream's error flag and may leave
  // nothing for the close to fail on, so the flag is checked as well.
  const bool failed_before = std::ferror(file_) != 0;
  const bool written =
      !failed_before && std::fflush(file_) == 0 && ::fsync(fileno(file_)) == 0;
  std::string why = failed_before ? "an earlier write failed" : written ? "" : errno_message();
  const bool closed = std::fclose(file_) == 0;
  if (!closed && why.empty()) why = errno_message();
  file_ = nullptr;
  if (!written || !closed)
    throw std::runtime_error("cannot write " + partial_.destination().string() + ": " + why);
  partial_.publish();
}

void write_file_atomically(const std::filesystem::path& destination, std::string_view contents) {
  PartialFile partial(destination);
  std::FILE* file = std::fopen(partial.path().c_str(), "wb");
  if (file == nullptr)
    throw std::runtime_error("cannot write " + partial.path().string() + ": " + errno_message());
  const bool written = std::fwrite(contents.data(), 1, contents.size(), file) == contents.size() &&
                       std::fflush(file) == 0 && ::fsync(fileno(file)) == 0;
  const std::string why = written ? std::string() : errno_message();
  if (std::fclose(file) != 0 || !written)
    throw std::runtime_error("cannot write " + partial.path().string() + ": " +
                             (why.empty() ? errno_message() : why));
  partial.publish();
}

}  // namespace sphlab
