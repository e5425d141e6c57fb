#include "sim/app/run_folder.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <system_error>
#include <thread>

#include "common/text.hpp"

namespace sphlab::app {

namespace {

namespace fs = std::filesystem;

// What a run writes into its lock file: enough for whoever finds the folder held to tell which
// run it is and whether it is still going.
// This machine's name as the lock file gives it.
std::string this_host() {
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0) return "an unknown host";
  return host;
}

std::string holder_text() {
  const std::string host = this_host();
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  ::gmtime_r(&now, &utc);
  char started[32] = {};
  std::strftime(started, sizeof started, "%Y-%m-%d %H:%M:%S UTC", &utc);
  return fmt::format("pid {} on {}, started {}\n", ::getpid(), host, started);
}

// The holder's text as another run wrote it, on one line and cut short (the file is anyone's to
// write, so it is not trusted to be short or printable).
std::string read_holder(int fd) {
  char text[512] = {};
  const ssize_t got = ::pread(fd, text, sizeof text - 1, 0);
  std::string holder(text, got > 0 ? static_cast<std::size_t>(got) : 0);
  for (char& c : holder)
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';
  while (!holder.empty() && holder.back() == ' ') holder.pop_back();
  return elide(holder, 200);
}

std::string quoted(const fs::path& path) {
  std::string text(1, '\'');
  text += elide(path.string(), 200);
  text += '\'';
  return text;
}

// Whether anything but folders lies in `folder` or below it (a link counts, and is not followed).
bool holds_files(const fs::path& folder) {
  std::error_code error;
  for (fs::recursive_directory_iterator entry(folder, error), end; entry != end;
       entry.increment(error)) {
    if (error) return true;  // what cannot be looked into is kept
    if (entry->is_symlink(error) || !entry->is_directory(error)) return true;
  }
  return bool(error);
}

// Removes `folder` and the folders below it, bottom up, each only if empty: never a file, even one
// another process has just put there.
void remove_empty_folders(const fs::path& folder) {
  std::error_code error;
  for (fs::directory_iterator entry(folder, error), end; !error && entry != end;
       entry.increment(error))
    if (!entry->is_symlink(error) && entry->is_directory(error))
      remove_empty_folders(entry->path());
  fs::remove(folder, error);
}

}  // namespace

namespace {

// A run that has just been killed holds its lock until the kernel has finished ending it, a
// moment after its parent sees it go; a run started at once after it (a resume) waits that
// moment rather than refusing. Longer than that, the folder is someone's.
constexpr auto lock_grace = std::chrono::milliseconds(1500);

// Whether the lock file names a process on this host that is alive and not a zombie: that run
// is in progress, and the folder is refused at once however soon it would end. A holder that is
// gone or dying, one on another host (a shared file system) or a file not yet written gets the
// grace.
bool holder_is_running(const std::string& holder) {
  unsigned long pid = 0;
  char host[256] = {};
  if (std::sscanf(holder.c_str(), "pid %lu on %255[^,],", &pid, host) != 2 || pid == 0)
    return false;
  if (host != this_host()) return false;
  std::ifstream stat_file("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  if (!std::getline(stat_file, stat)) return false;
  // "pid (command) state ...": the command may hold spaces and parentheses, the state follows
  // the last ')'.
  const std::size_t close = stat.rfind(')');
  if (close == std::string::npos || close + 2 >= stat.size()) return false;
  const char state = stat[close + 2];
  return state != 'Z' && state != 'X' && state != 'x';
}

bool lock_soon(int fd) {
  const auto give_up = std::chrono::steady_clock::now() + lock_grace;
  while (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int why = errno;
    if (why != EWOULDBLOCK || std::chrono::steady_clock::now() > give_up ||
        holder_is_running(read_holder(fd))) {
      errno = why;  // the caller tells a held folder from a failure by it
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

}  // namespace

RunFolder::RunFolder(fs::path folder) : folder_(std::move(folder)) {
  if (folder_.empty()) throw FolderError("output folder: expected a folder name, got an empty one");
  if (!folder_.has_filename()) folder_ = folder_.parent_path();  // "out/" is "out"
  const std::string name = "output folder " + quoted(folder_);
  try {
    // Created outermost first, remembering which this run made, so that a run that ends with
    // nothing written can take them away again.
    std::vector<fs::path> missing;
    std::error_code error;
    for (fs::path p = folder_; !p.empty() && !fs::exists(fs::symlink_status(p, error));
         p = p.parent_path()) {
      missing.push_back(p);
      if (p == p.parent_path()) break;
    }
    for (auto p = missing.rbegin(); p != missing.rend(); ++p) {
      if (fs::create_directory(*p, error)) {
        created_.push_back(*p);
      } else if (error) {
        throw FolderError(
            fmt::format("{}: cannot create {}: {}", name, quoted(*p), error.message()));
      }
    }
    if (!fs::is_directory(folder_, error))
      throw FolderError(fmt::format("{} exists and is not a folder", name));

    const fs::path lock = folder_ / lock_name;
    for (int attempt = 0;; ++attempt) {
      // O_NOFOLLOW: a link planted in the folder must not make the run truncate its target.
      const int fd =
          ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0644);
      if (fd < 0)
        throw FolderError(fmt::format("{}: cannot create its lock file {}: {}", name, lock_name,
                                      std::strerror(errno)));
      struct stat held {};
      if (::fstat(fd, &held) != 0 || !S_ISREG(held.st_mode)) {
        ::close(fd);
        throw FolderError(fmt::format("{}: {} in it is not a lock file", name, lock_name));
      }
      if (!lock_soon(fd)) {
        const int why = errno;
        const std::string holder = read_holder(fd);
        ::close(fd);
        if (why == EWOULDBLOCK)
          throw FolderError(
              fmt::format("{} is in use by another sphlab run ({}); wait for it to finish or give "
                          "another --out",
                          name, holder.empty() ? "one that has only just started" : holder));
        throw FolderError(
            fmt::format("{}: cannot lock {}: {}", name, lock_name, std::strerror(why)));
      }
      // The run that held it before may have removed the file between this open and this lock:
      // the lock is then on a file nobody else can find, and the one at the name must be taken.
      struct stat named {};
      if (::stat(lock.c_str(), &named) == 0 && named.st_ino == held.st_ino &&
          named.st_dev == held.st_dev) {
        lock_fd_ = fd;
        break;
      }
      ::close(fd);
      if (attempt == 100)
        throw FolderError(
            fmt::format("{}: cannot lock it: {} keeps being replaced", name, lock_name));
    }
    const std::string holder = holder_text();
    if (::ftruncate(lock_fd_, 0) != 0 ||
        ::pwrite(lock_fd_, holder.data(), holder.size(), 0) != static_cast<ssize_t>(holder.size()))
      throw FolderError(fmt::format("{}: cannot write its lock file {}: {}", name, lock_name,
                                    std::strerror(errno)));
    remove_stale_partials();
  } catch (...) {
    release();  // the constructor did not finish, so the destructor will not run
    throw;
  }
}

// With the lock held no other run writes here, so every partial file in the folder and its
// subfolders is a temporary some run was killed (SIGKILL, a power cut) before removing.
void RunFolder::remove_stale_partials() const {
  std::error_code error;
  for (fs::recursive_directory_iterator it(folder_, error), end; !error && it != end;
       it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (it.depth() > 1) it.disable_recursion_pending();
    if (name.size() > 9 && name.front() == '.' && name.ends_with(".partial") &&
        it->is_regular_file(error))
      fs::remove(it->path(), error);
  }
}

RunFolder::~RunFolder() {
  release();
}

void RunFolder::release() {
  if (lock_fd_ >= 0) {
    // Removed while still held, so that no run can take this file in between and then see it go.
    ::unlink((folder_ / lock_name).c_str());
    ::close(lock_fd_);
    lock_fd_ = -1;
  }
  // Folders only (the frames/ or snapshots/ a failed run made before writing into them) are
  // nothing worth keeping; a single file keeps the folder whole.
  for (auto p = created_.rbegin(); p != created_.rend(); ++p)
    if (!holds_files(*p)) remove_empty_folders(*p);
  created_.clear();
}

}  // namespace sphlab::app
