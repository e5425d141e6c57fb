// Text echoed back in messages (common/text.hpp): one line, no terminal control, a readable length.
#include <gtest/gtest.h>

#include <string>

#include "common/text.hpp"

namespace sphlab {
namespace {

TEST(OneLine, LineEndsAndControlBytesBecomeEscapes) {
  EXPECT_EQ(one_line("unit \"km\nkm\"\r"), "unit \"km\\nkm\"\\r");
  // A tab, an ANSI colour sequence (ESC [ 3 1 m), a NUL, a bell and DEL.
  EXPECT_EQ(one_line(std::string("a\tb\x1b[31mc\0d\x07\x7f", 13)), "a\\x09b\\x1b[31mc\\x00d\\x07\\x7f");
}

TEST(OneLine, PrintableAndMultibyteTextIsKept) {
  const std::string text = "ρ ≥ 0 in bodies.gas.density, got −1 (kg/m³)";
  EXPECT_EQ(one_line(text), text);
  for (const char c : one_line(std::string("\x01\x1f\x7f\n", 4)))
    EXPECT_TRUE(static_cast<unsigned char>(c) >= 0x20 && c != 0x7f) << int(c);
}

TEST(Elide, LongTextIsCutAtACharacterBoundaryWithItsLength) {
  EXPECT_EQ(elide("short", 80), "short");
  const std::string long_ascii(200, 'x');
  EXPECT_EQ(elide(long_ascii, 10), std::string(10, 'x') + "... (200 bytes)");
  // "é" is two bytes (0xC3 0xA9): a cut after byte 3 of "aéé..." would split the second one.
  std::string accents = "a";
  for (int k = 0; k < 50; ++k) accents += "é";
  const std::string cut = elide(accents, 4);
  EXPECT_EQ(cut, "aé... (101 bytes)");
}

}  // namespace
}  // namespace sphlab
