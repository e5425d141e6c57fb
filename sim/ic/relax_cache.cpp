#include "sim/ic/relax_cache.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "common/partial_file.hpp"

namespace sphlab::ic {

namespace {

constexpr char magic[] = "SPHLAB-RELAXED-BODY-1";

// FNV-1a, 64 bits: enough to tell a damaged file from a good one and to name entries.
std::uint64_t fnv1a(const void* data, std::size_t size, std::uint64_t hash = 0xcbf29ce484222325ULL) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 0x100000001b3ULL;
  return hash;
}

template <class T>
void write_array(std::ostream& out, const std::vector<T>& v, std::uint64_t& checksum) {
  const auto bytes = v.size() * sizeof(T);
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(bytes));
  checksum = fnv1a(v.data(), bytes, checksum);
}

// One cache entry opened for reading. Only a regular file is read: a FIFO or a device in an
// entry's place would block the run or never end, so the file is opened without blocking and
// anything else is treated as absent.
class EntryReader {
 public:
  explicit EntryReader(const std::filesystem::path& path)
      : fd_(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY)) {
    struct stat info {};
    if (fd_ < 0 || ::fstat(fd_, &info) != 0 || !S_ISREG(info.st_mode)) return;
    size_ = static_cast<std::uint64_t>(info.st_size);
    open_ = true;
  }
  ~EntryReader() {
    if (fd_ >= 0) ::close(fd_);
  }
  EntryReader(const EntryReader&) = delete;
  EntryReader& operator=(const EntryReader&) = delete;

  bool is_open() const { return open_; }
  std::uint64_t left() const { return size_ - offset_; }

  // Reads exactly `bytes`, or fails (a short file, a read error).
  bool read(void* into, std::size_t bytes) {
    auto* at = static_cast<char*>(into);
    while (bytes > 0) {
      const ssize_t got = ::read(fd_, at, bytes);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) return false;
      at += got;
      bytes -= static_cast<std::size_t>(got);
      offset_ += static_cast<std::uint64_t>(got);
    }
    return true;
  }
  template <class T>
  bool read_value(T& value) {
    return read(&value, sizeof value);
  }

 private:
  int fd_;
  bool open_ = false;
  std::uint64_t size_ = 0, offset_ = 0;
};

template <class T>
bool read_array(EntryReader& in, std::vector<T>& v, std::size_t n, std::uint64_t& checksum) {
  v.resize(n);
  const auto bytes = n * sizeof(T);
  if (!in.read(v.data(), bytes)) return false;
  checksum = fnv1a(v.data(), bytes, checksum);
  return true;
}

// What an entry holds per particle: position (3), mass, smoothing length, internal energy.
constexpr std::uint64_t bytes_per_particle = 6 * sizeof(double);

}  // namespace

std::string exact(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%a", value);
  return text;
}

std::filesystem::path RelaxCache::default_folder() {
  // An empty variable is unset, as for XDG_CACHE_HOME: taken as a folder, it would be the
  // current one, and the cache would fill whatever folder a run starts in.
  if (const char* chosen = std::getenv("SPHLAB_CACHE"); chosen && *chosen) return chosen;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return std::filesystem::path(xdg) / "sphlab";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache" / "sphlab";
  return std::filesystem::path(".cache") / "sphlab";
}

RelaxCache::RelaxCache(std::filesystem::path folder) : folder_(std::move(folder)) {}

std::filesystem::path RelaxCache::path_for(const std::string& key) const {
  char name[40];
  std::snprintf(name, sizeof name, "relaxed-%016llx.bin",
                static_cast<unsigned long long>(fnv1a(key.data(), key.size())));
  return folder_ / name;
}

std::optional<Particles> RelaxCache::load(const std::string& key) const {
  EntryReader in(path_for(key));
  if (!in.is_open()) return std::nullopt;
  char header[sizeof magic] = {};
  std::uint64_t key_size = 0, count = 0;
  if (!in.read(header, sizeof magic) || std::memcmp(header, magic, sizeof magic) != 0 ||
      !in.read_value(key_size) || key_size != key.size())
    return std::nullopt;
  std::string stored(key_size, '\0');
  if (!in.read(stored.data(), key_size) || stored != key || !in.read_value(count))
    return std::nullopt;
  // The count must be what the rest of the file holds (the arrays and the checksum), checked
  // before anything is allocated: a damaged count would otherwise ask for gigabytes.
  constexpr std::uint64_t checksum_bytes = sizeof(std::uint64_t);
  if (in.left() < checksum_bytes) return std::nullopt;
  const std::uint64_t arrays = in.left() - checksum_bytes;
  if (arrays % bytes_per_particle != 0 || count != arrays / bytes_per_particle) return std::nullopt;
  Particles body;
  std::uint64_t checksum = fnv1a(key.data(), key.size());
  std::vector<double> position;
  if (!read_array(in, position, 3 * count, checksum) ||
      !read_array(in, body.mass, count, checksum) ||
      !read_array(in, body.smoothing_length, count, checksum) ||
      !read_array(in, body.internal_energy, count, checksum))
    return std::nullopt;
  std::uint64_t stored_checksum = 0;
  if (!in.read_value(stored_checksum) || stored_checksum != checksum || in.left() != 0)
    return std::nullopt;
  const std::vector<double> mass = body.mass, h = body.smoothing_length, u = body.internal_energy;
  body.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    body.position[i] = Vec3(position[3 * i], position[3 * i + 1], position[3 * i + 2]);
    body.mass[i] = mass[i];
    body.smoothing_length[i] = h[i];
    body.internal_energy[i] = u[i];
    body.id[i] = static_cast<std::uint32_t>(i);
  }
  return body;
}

bool RelaxCache::store(const std::string& key, const Particles& body) const {
  std::error_code ec;
  std::filesystem::create_directories(folder_, ec);
  std::ostringstream out(std::ios::binary);
  const std::uint64_t key_size = key.size(), count = body.size();
  out.write(magic, sizeof magic);
  out.write(reinterpret_cast<const char*>(&key_size), sizeof key_size);
  out.write(key.data(), static_cast<std::streamsize>(key.size()));
  out.write(reinterpret_cast<const char*>(&count), sizeof count);
  std::uint64_t checksum = fnv1a(key.data(), key.size());
  std::vector<double> position(3 * body.size());
  for (std::size_t i = 0; i < body.size(); ++i)
    for (int k = 0; k < 3; ++k) position[3 * i + k] = body.position[i][k];
  write_array(out, position, checksum);
  write_array(out, body.mass, checksum);
  write_array(out, body.smoothing_length, checksum);
  write_array(out, body.internal_energy, checksum);
  out.write(reinterpret_cast<const char*>(&checksum), sizeof checksum);
  try {
    write_file_atomically(path_for(key), out.view());
  } catch (const std::runtime_error&) {
    return false;  // an unwritable cache costs only the time to relax again
  }
  return true;
}

}  // namespace sphlab::ic
