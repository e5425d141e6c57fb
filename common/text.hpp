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

// `text` on one line that a terminal shows as it is: line ends as \n and \r, the other control
// bytes (a tab, an escape that would recolour or move the cursor, DEL) as \xNN. A message
// repeats what the user gave (a key, a value, a --set, a parser's quote of the input), and the
// program prints a refusal as one line.
inline std::string one_line(std::string_view text) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (u < 0x20 || u == 0x7f) out += {'\\', 'x', hex[u >> 4], hex[u & 15]};
    else out += c;
  }
  return out;
}

}  // namespace sphlab
