// Black-box tests of `phri calibrate-people`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "test_support.hpp"

namespace phri {
namespace {

TEST(CalibratePeopleCli, BadInputGivesOneLineErrors) {
  test::TempDir dir;
  test::expectOneLineError(test::runCli("calibrate-people --out " + dir.path("p.yaml")), "--data");
  test::expectOneLineError(test::runCli("calibrate-people --data " + test::sourcePath("deploy/tasks/study.yaml") + " --out " +
                                        dir.path("p.yaml")),
                           "study.yaml");
  const std::string empty = dir.path("empty.json");
  std::ofstream(empty) << R"({"pushes": []})";
  test::expectOneLineError(test::runCli("calibrate-people --data " + empty + " --out " + dir.path("p.yaml")), "corrections");
  test::expectOneLineError(test::runCli("calibrate-people --data " + empty + " --fit-participants some --out " + dir.path("p.yaml")),
                           "--fit-participants");
  EXPECT_FALSE(std::filesystem::exists(dir.path("p.yaml")));
}

}  // namespace
}  // namespace phri
