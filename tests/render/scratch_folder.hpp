// A fresh, empty temporary folder per test, removed with everything in it afterwards, that can
// count what the code under test left in it.
#pragma once

#include <cstddef>
#include <filesystem>

#include "tests/support/scratch_folder.hpp"

namespace sphlab::render::testing {

class ScratchFolder : public sphlab::testing::ScratchFolder {
 public:
  ScratchFolder() : sphlab::testing::ScratchFolder("sphlab-render-test") {}

  std::size_t file_count() const {
    std::size_t count = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(path())) ++count;
    return count;
  }
};

}  // namespace sphlab::render::testing
