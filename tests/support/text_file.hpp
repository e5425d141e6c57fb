// Small helpers for tests that run the program through the shell and read what it wrote.
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace sphlab::testing {

// The whole file as bytes; empty if it cannot be read.
inline std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// `text` in single quotes for the shell (the tests' paths hold no quote).
inline std::string quote(const std::string& text) { return "'" + text + "'"; }

}  // namespace sphlab::testing
