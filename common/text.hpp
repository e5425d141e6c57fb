// Text echoed back to the user. A value from a scene or the command line may be of any length (a
// fuzzer's 10 MB title), and a message or progress line that repeats it whole floods the
// terminal and buries what the line says; such values are cut to a readable length.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace sphlab {

// `text` itself when it has at most `max_bytes` bytes; otherwise its first `max_bytes` (cut at a
// UTF-8 character boundary, so the terminal shows no broken character) and "... (N bytes)".
inline std::string elide(std::string_view text, std::size_t max_bytes = 80) {
  if (text.size() <= max_bytes) return std::string(text);
  std::size_t cut = max_bytes;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80)
    --cut;  // continuation byte
  return std::string(text.substr(0, cut)) + "... (" + std::to_string(text.size()) + " bytes)";
}

}  // namespace sphlab
