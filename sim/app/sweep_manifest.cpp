#include "sim/app/sweep_manifest.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include "common/partial_file.hpp"

namespace sphlab::app::sweep {

namespace fs = std::filesystem;

fs::path manifest_path(const fs::path& sweep_folder) { return sweep_folder / "sweep.json"; }

nlohmann::json read_manifest(const fs::path& sweep_folder) {
  const fs::path file = manifest_path(sweep_folder);
  std::ifstream in(file);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot be read", file.string()));
  nlohmann::json manifest = nlohmann::json::parse(in, nullptr, false);
  if (manifest.is_discarded() || !manifest.is_object() ||
      manifest.value("format", "") != manifest_format ||
      manifest.value("version", 0) != manifest_version || !manifest.contains("members"))
    throw std::runtime_error(fmt::format(
        "{}: not a sweep manifest (format \"{}\", version {})", file.string(), manifest_format,
        manifest_version));
  return manifest;
}

void write_manifest(const fs::path& sweep_folder, const nlohmann::json& manifest) {
  PartialFile partial(manifest_path(sweep_folder));
  {
    std::ofstream out(partial.path());
    out << manifest.dump(2) << '\n';
    if (!out.flush())
      throw std::runtime_error(fmt::format("{}: cannot be written", partial.path().string()));
  }
  partial.publish();
}

nlohmann::json update_manifest(const fs::path& sweep_folder,
                               const std::function<void(nlohmann::json&)>& change) {
  const fs::path lock_file = sweep_folder / ".sweep.json.lock";
  const int fd = ::open(lock_file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(fmt::format("{}: cannot be opened", lock_file.string()));
  if (::flock(fd, LOCK_EX) != 0) {
    ::close(fd);
    throw std::runtime_error(fmt::format("{}: cannot be locked", lock_file.string()));
  }
  try {
    nlohmann::json manifest = read_manifest(sweep_folder);
    change(manifest);
    write_manifest(sweep_folder, manifest);
    ::close(fd);  // releases the lock
    return manifest;
  } catch (...) {
    ::close(fd);
    throw;
  }
}

SweepProgress progress_of(const nlohmann::json& manifest, double now) {
  SweepProgress p;
  double done_wall = 0;
  std::vector<double> running_for;
  for (const auto& member : manifest["members"]) {
    const std::string state = member.value("state", "pending");
    if (state == "done") {
      ++p.done;
      done_wall += member.value("wall_seconds", 0.0);
    } else if (state == "failed") {
      ++p.failed;
    } else if (state == "running") {
      ++p.running;
      running_for.push_back(now - member.value("started", now));
    } else {
      ++p.pending;
    }
  }
  if (p.done > 0) {
    const double mean = done_wall / p.done;
    double left = p.pending * mean;
    for (const double t : running_for) left += std::max(0.0, mean - t);
    const int jobs = std::max(1, manifest.value("jobs", 1));
    p.eta_seconds = left / std::min(jobs, std::max(1, p.pending + p.running));
  }
  return p;
}

std::string progress_line(const nlohmann::json& manifest, std::size_t index, double now) {
  const auto& members = manifest["members"];
  const auto& member = members.at(index);
  const std::string state = member.value("state", "pending");
  std::string what = state;
  if (state == "done")
    what = fmt::format("done in {:.1f} s", member.value("wall_seconds", 0.0));
  else if (state == "running")
    what = member.value("resumed", false) ? "running (resumed from its checkpoint)" : "running";
  else if (state == "failed" || state == "pending")
    if (const std::string message = member.value("message", ""); !message.empty())
      what += ": " + message;
  const SweepProgress p = progress_of(manifest, now);
  const std::string eta =
      p.pending + p.running == 0 ? "all members over"
      : p.eta_seconds < 0        ? "time left not known until a member is done"
                                 : fmt::format("about {:.0f} s left", p.eta_seconds);
  return fmt::format("sweep: member {}/{} ({}) {} — {} done, {} failed, {} running, {} pending; {}",
                     index + 1, members.size(), member.value("label", ""), what, p.done, p.failed,
                     p.running, p.pending, eta);
}

}  // namespace sphlab::app::sweep
