// StateFile: an unusable file is moved aside and reported in one line, a failed write leaves
// the previous file as it was, nothing throws.
#include <gtest/gtest.h>

#include <filesystem>

#include <phri/formats/state_file.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

int readNumber(const std::string& path) {
  const std::string text = test::readFile(path);
  if (text.empty() || text.find_first_not_of("0123456789\n") != std::string::npos) throw InputError(path, "not a number");
  return std::stoi(text);
}

TEST(StateFile, LoadsAGoodFileAndFindsNothingWithoutOne) {
  test::TempDir dir;
  StateFile absent(dir.path("none"));
  EXPECT_FALSE(absent.load<int>(readNumber));
  EXPECT_FALSE(absent.problem());
  StateFile good(dir.file("n", "42\n"));
  EXPECT_EQ(good.load<int>(readNumber), 42);
  EXPECT_FALSE(good.problem());
  StateFile none("");
  EXPECT_FALSE(none.enabled());
  EXPECT_FALSE(none.load<int>(readNumber));
  EXPECT_FALSE(none.save("1"));
}

TEST(StateFile, AnUnusableFileIsMovedAsideAndKept) {
  test::TempDir dir;
  const std::string path = dir.file("n", "4x");
  StateFile file(path);
  EXPECT_FALSE(file.load<int>(readNumber));
  ASSERT_TRUE(file.problem());
  EXPECT_EQ(*file.problem(), "state file unusable (" + path + ": not a number); moved to " + file.setAsidePath());
  EXPECT_EQ(file.setAsidePath().rfind(path + ".corrupt-", 0), 0u);
  EXPECT_EQ(test::readFile(file.setAsidePath()), "4x");
  EXPECT_FALSE(std::filesystem::exists(path));
  // A dangling symbolic link is there but unreadable: moved aside as well.
  const std::string link = dir.path("link");
  std::filesystem::create_symlink(dir.path("nowhere"), link);
  StateFile dangling(link);
  EXPECT_FALSE(dangling.load<int>(readNumber));
  ASSERT_TRUE(dangling.problem());
  EXPECT_TRUE(std::filesystem::is_symlink(dangling.setAsidePath()));
}

TEST(StateFile, AFailedWriteKeepsThePreviousFile) {
  test::TempDir dir;
  const std::string path = dir.path("n");
  StateFile file(path);
  EXPECT_FALSE(file.save("1\n"));
  EXPECT_EQ(file.load<int>(readNumber), 1);
  // Full disk: the temporary file is /dev/full.
  std::filesystem::create_symlink("/dev/full", path + ".tmp");
  const auto error = file.save("2\n");
  ASSERT_TRUE(error);
  EXPECT_EQ(*error, path + ": write failed (No space left on device); the previous state file is kept");
  EXPECT_EQ(file.writeError(), error);
  EXPECT_EQ(test::readFile(path), "1\n");
  EXPECT_TRUE(std::filesystem::is_symlink(path + ".tmp"));  // /dev/full itself is left alone
  // No directory to write in.
  StateFile nowhere(dir.path("missing/n"));
  ASSERT_TRUE(nowhere.save("3\n"));
  EXPECT_NE(nowhere.writeError()->find("cannot write file (No such file or directory)"), std::string::npos);
  std::filesystem::remove(path + ".tmp");
  EXPECT_FALSE(file.save("4\n"));
  EXPECT_FALSE(file.writeError());
  EXPECT_EQ(test::readFile(path), "4\n");
}

}  // namespace
}  // namespace phri
