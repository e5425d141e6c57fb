#include "sim/app/progress_display.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace sphlab::app {

std::string format_clock(double seconds) {
  const long s = std::lround(std::max(seconds, 0.0));
  if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

ProgressDisplay::ProgressDisplay(Units units)
    : units_(std::move(units)), terminal_(isatty(STDERR_FILENO) == 1) {}

void ProgressDisplay::update(const Progress& p) {
  const double fraction = p.end_time > 0 ? std::min(p.time / p.end_time, 1.0) : 1.0;
  const std::string eta = p.eta_seconds < 0 ? "--:--" : format_clock(p.eta_seconds);
  const std::string text = fmt::format(
      "t = {:.4g} / {:.4g} {}  {:5.1f}%  step {}  {} particles  wall {}  ETA {}",
      p.time / units_.time, p.end_time / units_.time, units_.time_name, 100 * fraction, p.steps,
      p.particles, format_clock(p.wall_seconds), eta);
  show(text, p.wall_seconds, p.finished);
}

void ProgressDisplay::show(const std::string& text, double wall_seconds, bool finished) {
  if (terminal_) {
    std::fprintf(stderr, "\r\033[K%s", text.c_str());
    line_open_ = true;
  } else if (wall_seconds - last_plain_line_ >= 5.0 || finished) {
    std::fprintf(stderr, "%s\n", text.c_str());
    last_plain_line_ = wall_seconds;
  }
  std::fflush(stderr);
}

void ProgressDisplay::finish() {
  if (line_open_) std::fputc('\n', stderr);
  line_open_ = false;
}

void ProgressDisplay::message(const std::string& line) {
  finish();
  std::fprintf(stderr, "%s\n", line.c_str());
}

}  // namespace sphlab::app
