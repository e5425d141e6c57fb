#pragma once

#include <cstddef>
#include <string>

#include "sim/scene/units.hpp"

namespace sphlab::app {

struct Progress {
  double time = 0, end_time = 0;  // s
  long steps = 0;
  std::size_t particles = 0;
  double wall_seconds = 0;
  double eta_seconds = -1;  // < 0: not known yet
  int outputs = 0;
  bool finished = false;    // the last report of the run
};

// Progress on stderr: rewritten in place on a terminal, plain lines (every few seconds)
// otherwise, so logs from CI or cron stay readable.
class ProgressDisplay {
 public:
  explicit ProgressDisplay(Units units);
  void update(const Progress& progress);
  // Any progress text, shown as update() shows its own (`finished`: always, as the last line).
  void show(const std::string& text, double wall_seconds, bool finished);
  void finish();  // ends the in-place line
  void message(const std::string& line);

 private:
  Units units_;
  bool terminal_;
  double last_plain_line_ = -1e9;
  bool line_open_ = false;
};

std::string format_clock(double seconds);  // "1:02:03" or "2:03"

}  // namespace sphlab::app
