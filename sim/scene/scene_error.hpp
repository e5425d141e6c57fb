#pragma once

#include <stdexcept>
#include <string>

#include "common/text.hpp"

namespace sphlab {

// A scene that cannot be run: the message names the file, the key and what was expected.
// The program prints it and exits with status 2 before writing anything.
class SceneError : public std::runtime_error {
 public:
  // The message repeats names and values from the scene or the command line (a unit, a body's
  // name, a quoted key), which may hold a line end or a terminal's control bytes: they are
  // written as escapes here, so that every refusal is the one line it promises.
  explicit SceneError(const std::string& message) : std::runtime_error(one_line(message)) {}
};

}  // namespace sphlab
