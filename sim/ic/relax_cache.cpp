#include "sim/ic/relax_cache.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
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

template <class T>
bool read_array(std::ifstream& in, std::vector<T>& v, std::size_t n, std::uint64_t& checksum) {
  v.resize(n);
  const auto bytes = n * sizeof(T);
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(bytes));
  if (!in) return false;
  checksum = fnv1a(v.data(), bytes, checksum);
  return true;
}

}  // namespace

std::string exact(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%a", value);
  return text;
}

std::filesystem::path RelaxCache::default_folder() {
  if (const char* explicit_folder = std::getenv("SPHLAB_CACHE")) return explicit_folder;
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
  std::ifstream in(path_for(key), std::ios::binary);
  if (!in) return std::nullopt;
  char header[sizeof magic] = {};
  in.read(header, sizeof magic);
  std::uint64_t key_size = 0, count = 0;
  in.read(reinterpret_cast<char*>(&key_size), sizeof key_size);
  if (!in || std::memcmp(header, magic, sizeof magic) != 0 || key_size != key.size()) return std::nullopt;
  std::string stored(key_size, '\0');
  in.read(stored.data(), static_cast<std::streamsize>(key_size));
  in.read(reinterpret_cast<char*>(&count), sizeof count);
  if (!in || stored != key || count > (std::uint64_t{1} << 32)) return std::nullopt;
  Particles body;
  std::uint64_t checksum = fnv1a(key.data(), key.size());
  std::vector<double> position;
  if (!read_array(in, position, 3 * count, checksum) ||
      !read_array(in, body.mass, count, checksum) ||
      !read_array(in, body.smoothing_length, count, checksum) ||
      !read_array(in, body.internal_energy, count, checksum))
    return std::nullopt;
  std::uint64_t stored_checksum = 0;
  in.read(reinterpret_cast<char*>(&stored_checksum), sizeof stored_checksum);
  if (!in || stored_checksum != checksum || in.peek() != std::char_traits<char>::eof()) return std::nullopt;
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
