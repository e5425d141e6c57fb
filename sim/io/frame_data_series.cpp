#include "sim/io/frame_data_series.hpp"

#include <time.h>

#include <utility>

#include "common/stopwatch.hpp"

namespace sphlab::io {

namespace {

// Frames waiting for the writer before submit() blocks: enough to ride out a slow disk for a
// moment, few enough that their copies (about 40 bytes per particle each) stay small.
constexpr std::size_t queue_capacity = 3;

// CPU time of the calling thread: what writing took from the cores the simulation shares, which
// its wall time on a busy machine overstates.
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

FrameDataSeries::FrameDataSeries(const std::filesystem::path& run_folder, bool enabled,
                                 const FrameDataRun& run, std::size_t first_frame)
    : enabled_(enabled),
      run_folder_(run_folder),
      folder_(frame_data_folder(run_folder)),
      next_index_(first_frame) {
  if (first_frame == 0) remove_frame_data(run_folder);
  if (!enabled_) return;
  write_run_record(run_folder, run);
  writer_ = std::thread([this] { run_writer(); });
}

FrameDataSeries::~FrameDataSeries() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  work_.notify_all();
  if (writer_.joinable()) writer_.join();
}

void FrameDataSeries::rethrow_error() {
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void FrameDataSeries::submit(FrameRecord record) {
  if (!enabled_) return;
  std::unique_lock lock(mutex_);
  space_.wait(lock, [&] { return queue_.size() < queue_capacity || error_; });
  rethrow_error();
  queue_.emplace_back(next_index_++, std::move(record));
  lock.unlock();
  work_.notify_one();
}

void FrameDataSeries::finish() {
  if (!enabled_) return;
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [&] { return (queue_.empty() && !writing_) || error_; });
  rethrow_error();
}

void FrameDataSeries::run_writer() {
  std::unique_lock lock(mutex_);
  for (;;) {
    work_.wait(lock, [&] { return !queue_.empty() || stopping_; });
    if (queue_.empty()) return;  // stopping, with nothing left
    auto [index, record] = std::move(queue_.front());
    queue_.pop_front();
    writing_ = true;
    lock.unlock();
    space_.notify_one();
    const Stopwatch clock;
    const double cpu_start = thread_cpu_seconds();
    std::exception_ptr error;
    std::uintmax_t size = 0;
    const std::filesystem::path file = frame_path(run_folder_, index);
    try {
      write_frame(file, record);
      size = std::filesystem::file_size(file);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    writing_ = false;
    seconds_ += clock.seconds();
    cpu_seconds_ += thread_cpu_seconds() - cpu_start;
    if (error) {
      error_ = error;
      queue_.clear();  // a later frame would leave a gap after the one that failed
    } else {
      ++written_;
      bytes_ += size;
      particle_frames_ += record.view.size();
    }
    space_.notify_all();
    idle_.notify_all();
  }
}

std::size_t FrameDataSeries::written() const {
  std::lock_guard lock(mutex_);
  return written_;
}
std::uintmax_t FrameDataSeries::bytes() const {
  std::lock_guard lock(mutex_);
  return bytes_;
}
std::uintmax_t FrameDataSeries::particle_frames() const {
  std::lock_guard lock(mutex_);
  return particle_frames_;
}
double FrameDataSeries::seconds() const {
  std::lock_guard lock(mutex_);
  return seconds_;
}
double FrameDataSeries::cpu_seconds() const {
  std::lock_guard lock(mutex_);
  return cpu_seconds_;
}

}  // namespace sphlab::io
