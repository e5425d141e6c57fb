// Fuzz target: the relax cache's entry reader (sphlab::ic::RelaxCache::load). The input is the
// file found in an entry's place; the reader must take it or report it absent (the body is then
// relaxed again), never throw, crash or allocate what the file's length does not hold.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "sim/ic/relax_cache.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sphlab;
  const ic::RelaxCache cache(fuzz::scratch_folder());
  const std::string key = fuzz::relax_seed_key;
  fuzz::write_bytes(cache.path_for(key),
                    std::string_view(reinterpret_cast<const char*>(data), size));
  if (const auto body = cache.load(key)) {
    const std::size_t n = body->size();
    if (body->mass.size() != n || body->smoothing_length.size() != n ||
        body->internal_energy.size() != n || n > size)
      fuzz::finding("a loaded entry whose arrays disagree with its count");
  }
  return 0;
}
