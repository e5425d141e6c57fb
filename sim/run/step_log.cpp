#include "sim/run/step_log.hpp"

#include <cstdio>
#include <utility>

namespace sphlab {

StepLog::StepLog(std::filesystem::path path)
    : file_(std::move(path), "step time dt active occupied_bins wall_ms\n") {}

StepLog::StepLog(std::filesystem::path path, std::string_view written_before)
    : file_(std::move(path), written_before) {}

void StepLog::write(const StepRecord& s) {
  std::fprintf(file_.get(), "%ld %.9e %.6e %zu %d %.3f\n", s.step, s.time, s.dt, s.active, s.bins,
               1e3 * s.wall_seconds);
}

}  // namespace sphlab
