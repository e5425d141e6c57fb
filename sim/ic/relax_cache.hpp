#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "sim/core/particles.hpp"

namespace sphlab::ic {

// Relaxed bodies on disk, so that a second run starts at once. An entry is keyed by a text
// that lists every parameter the relaxation depends on (written exactly, as hexadecimal
// floats); the file name is a hash of the key and the file holds the key itself, a count and
// the arrays, then a checksum. Anything that does not match (another key, a short or corrupt
// file, a count the file's length does not hold, another format, something other than a regular
// file) is reported as absent, so the body is rebuilt, never trusted.
class RelaxCache {
 public:
  // The folder: $SPHLAB_CACHE, else $XDG_CACHE_HOME/sphlab, else ~/.cache/sphlab (a variable
  // set to the empty string counts as unset).
  static std::filesystem::path default_folder();
  explicit RelaxCache(std::filesystem::path folder = default_folder());

  std::optional<Particles> load(const std::string& key) const;
  // Writes to a temporary file and renames it; a failure to write only costs the cache.
  bool store(const std::string& key, const Particles& body) const;
  std::filesystem::path path_for(const std::string& key) const;

 private:
  std::filesystem::path folder_;
};

// Exact text of a double, for cache keys.
std::string exact(double value);

}  // namespace sphlab::ic
