// InputError: one line whatever the input holds (found by tests/fuzz: a THETA whose feature name
// held a newline made a two-line error, a forged line in the service's log).
#include <gtest/gtest.h>

#include <phri/util/error.hpp>

namespace phri {
namespace {

TEST(InputError, NamesTheInputAndTheProblem) {
  const InputError e("THETA", "unknown feature 'cup'");
  EXPECT_STREQ(e.what(), "THETA: unknown feature 'cup'");
  EXPECT_EQ(e.input(), "THETA");
  EXPECT_EQ(e.problem(), "unknown feature 'cup'");
}

TEST(InputError, ControlCharactersAreEscapedSoTheErrorStaysOneLine) {
  const InputError e("a\nfile", std::string("feature 'x\n2026-01-01 [phri-arm-sim] info forged\r\t\x1b[31m") + '\0' + "'");
  EXPECT_STREQ(e.what(), "a\\nfile: feature 'x\\n2026-01-01 [phri-arm-sim] info forged\\r\\t\\x1b[31m\\x00'");
  EXPECT_EQ(e.input(), "a\\nfile");
}

TEST(InputError, OtherTextIsKeptAsIs) {
  const InputError e("θ̂ file", "θ_table is NaN");
  EXPECT_STREQ(e.what(), "θ̂ file: θ_table is NaN");
}

}  // namespace
}  // namespace phri
