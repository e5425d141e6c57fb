#include "sim/run/step_log.hpp"

#include <cerrno>
#include <stdexcept>
#include <system_error>

namespace sphlab {

StepLog::StepLog(std::filesystem::path path) : path_(std::move(path)) {
  temporary_ = path_;
  temporary_.replace_filename(
      std::string(".").append(path_.filename().string()).append(".partial"));
  file_ = std::fopen(temporary_.c_str(), "w");
  if (file_ == nullptr)
    throw std::runtime_error("cannot write " + temporary_.string() + ": " +
                             std::error_code(errno, std::generic_category()).message());
  std::fputs("step time dt active bins wall_ms\n", file_);
}

StepLog::~StepLog() {
  if (file_ != nullptr) {
    std::fclose(file_);
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
  }
}

void StepLog::write(long step, double time, double dt, std::size_t active, int bins,
                    double wall_seconds) {
  std::fprintf(file_, "%ld %.9e %.6e %zu %d %.3f\n", step, time, dt, active, bins,
               1e3 * wall_seconds);
}

void StepLog::commit() {
  if (file_ == nullptr) return;
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok) throw std::runtime_error("cannot finish writing " + temporary_.string());
  std::filesystem::rename(temporary_, path_);
}

}  // namespace sphlab
