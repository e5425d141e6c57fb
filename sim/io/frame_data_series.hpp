#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>

#include "sim/io/frame_data.hpp"

namespace sphlab::io {

// The frame data of one run, written on a thread of its own so that compressing it does not
// hold up the simulation: the run record at once, then one file per submitted frame,
// frame_NNNNN.hdf5 from `first_frame` on. A run starting from frame 0 first removes an earlier
// run's frame data from the folder, so that frames of two runs never mix.
class FrameDataSeries {
 public:
  // Disabled ([output] frame_data = false): writes nothing, and still removes stale frame data.
  FrameDataSeries(const std::filesystem::path& run_folder, bool enabled, const FrameDataRun& run,
                  std::size_t first_frame = 0);
  // Waits for the frames queued so far (errors are then dropped: call finish() to see them).
  ~FrameDataSeries();
  FrameDataSeries(const FrameDataSeries&) = delete;
  FrameDataSeries& operator=(const FrameDataSeries&) = delete;

  // Queues the next frame; blocks only while a few wait already. Rethrows a write error of an
  // earlier frame (FrameDataError naming the file).
  void submit(FrameRecord record);
  // Waits until every queued frame is written; rethrows a write error.
  void finish();

  bool enabled() const { return enabled_; }
  const std::filesystem::path& folder() const { return folder_; }
  // Totals of the frames written so far (call after finish() for the whole run).
  std::size_t written() const;
  std::uintmax_t bytes() const;
  std::uintmax_t particle_frames() const;  // particles summed over the frames written
  double seconds() const;                  // wall time the writer thread spent writing
  double cpu_seconds() const;              // CPU time it spent (all of it its own thread's)

 private:
  void run_writer();
  void rethrow_error();  // caller holds mutex_

  bool enabled_;
  std::filesystem::path run_folder_, folder_;
  std::size_t next_index_;
  mutable std::mutex mutex_;
  std::condition_variable work_, space_, idle_;
  std::deque<std::pair<std::size_t, FrameRecord>> queue_;
  bool writing_ = false, stopping_ = false;
  std::exception_ptr error_;
  std::size_t written_ = 0;
  std::uintmax_t bytes_ = 0, particle_frames_ = 0;
  double seconds_ = 0, cpu_seconds_ = 0;
  std::thread writer_;
};

}  // namespace sphlab::io
