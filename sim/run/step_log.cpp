#include "sim/run/step_log.hpp"

#include <cstdio>
#include <utility>

namespace sphlab {

StepLog::StepLog(std::filesystem::path path)
    : file_(std::move(path), "step time dt active bins wall_ms\n") {}

void StepLog::write(long step, double time, double dt, std::size_t active, int bins,
                    double wall_seconds) {
  std::fprintf(file_.get(), "%ld %.9e %.6e %zu %d %.3f\n", step, time, dt, active, bins,
               1e3 * wall_seconds);
}

}  // namespace sphlab
