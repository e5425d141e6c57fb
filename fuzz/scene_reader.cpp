// Fuzz target: the scene reader with --set overrides (sphlab::load_scene). The input is a scene
// file, optionally followed by a line "--set" and one override per line. A scene is accepted or
// refused with a SceneError that names the file on one line; anything else (another exception,
// a crash, a sanitizer report) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz/fuzz_support.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/scene_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sphlab;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view separator = "\n--set\n";
  const std::size_t split = input.find(separator);
  std::vector<std::string> overrides;
  if (split != std::string_view::npos) {
    std::string_view rest = input.substr(split + separator.size());
    while (!rest.empty()) {
      const std::size_t end = rest.find('\n');
      if (const std::string_view line = rest.substr(0, end); !line.empty())
        overrides.emplace_back(line);
      rest = end == std::string_view::npos ? std::string_view{} : rest.substr(end + 1);
    }
  }
  const std::filesystem::path file = fuzz::scratch_folder() / "scene.toml";
  fuzz::write_bytes(file, input.substr(0, split));
  try {
    const Scene scene = load_scene(file, overrides);
    // What the run derives first from an accepted scene: the frames it will draw.
    if (scene.frame_count() == 0) fuzz::finding("an accepted scene with no frames");
  } catch (const SceneError& error) {
    fuzz::expect_clear_message(error.what(), file.string());
  }
  return 0;
}
