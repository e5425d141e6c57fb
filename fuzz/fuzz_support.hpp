// What every fuzz target shares: a scratch folder for inputs that the code under test reads from
// a file, and the check that a rejection is a clear message.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

namespace sphlab::fuzz {

// The key the relax-cache target reads and its seed entry is written under (make_seeds.cpp).
inline constexpr char relax_seed_key[] = "sphlab fuzz seed entry";

// A folder of this process's own (libFuzzer's -jobs runs several processes side by side),
// removed when the process exits.
inline const std::filesystem::path& scratch_folder() {
  static const std::filesystem::path folder = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::filesystem::path path = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") /
                                 ("sphlab-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(scratch_folder(), ignored);
    });
    return path;
  }();
  return folder;
}

inline void write_bytes(const std::filesystem::path& file, std::string_view bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// A finding: prints why and aborts, so that libFuzzer (or the replay driver) keeps the input.
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "sphlab fuzz finding: %s\n", what.c_str());
  std::abort();
}

// The program prints a rejection as one line on stderr: the message must say something, fit on
// that line (no line end, and no other control byte: a carriage return or an escape sequence
// from the input would rewrite what the terminal shows) and name `must_name` (the file) when
// given.
inline void expect_clear_message(std::string_view message, std::string_view must_name = {}) {
  if (message.empty()) finding("an empty error message");
  if (message.find('\n') != std::string_view::npos)
    finding("a message of several lines: " + std::string(message));
  for (const char c : message)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      finding("a message with the control byte " + std::to_string(static_cast<unsigned char>(c)) +
              ": " + std::string(message));
  if (!must_name.empty() && message.find(must_name) == std::string_view::npos)
    finding("a message that does not name " + std::string(must_name) + ": " +
            std::string(message));
}

}  // namespace sphlab::fuzz
