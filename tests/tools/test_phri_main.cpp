// The phri command line (tools/phri/main.cpp): the exit codes and one-line errors every command
// shares.
#include <gtest/gtest.h>

#include <phri/formats/trajectory_file.hpp>
#include <phri/task/task_file.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

const char* kStart = "1.8186,2.6459,0.0663,1.7767,3.9130,3.7856,5.4245";

// The exit codes every phri executable shares: 2 for bad input (an unknown option, a missing
// required one, a config file that is not there or not YAML), with one line naming it; 1 for
// a runtime failure (LCM cannot be opened).
TEST(Cli, ExitCodes) {
  test::TempDir dir;
  const std::string line = dir.path("line.json");
  writeTrajectoryFile(loadTask(test::defaultTask()).straightLine(), line);
  const std::string infer = "infer --task " + test::defaultTask() + " --trajectory " + line + " --push-time 4 --push 1,2,3,4,5,6,7";
  test::expectOneLineError(test::runCli("fk --no-such-option 1 --robot " + test::jacoUrdf() + " --q " + kStart), "--no-such-option");
  test::expectOneLineError(test::runCli("plan"), "--task is required");
  test::expectOneLineError(test::runCli(infer + " --config " + dir.path("missing.yaml")), "missing.yaml: no such file");
  test::expectOneLineError(test::runCli(infer + " --config " + dir.file("malformed.yaml", "relevance: [\n")),
                           "malformed.yaml: malformed YAML");
  const auto no_lcm = test::runCli("wait-arrival --task " + test::defaultTask() + " --lcm-url nosuch:// --timeout 1");
  EXPECT_EQ(no_lcm.exit_code, 1) << no_lcm.err;
  EXPECT_NE(no_lcm.err.find("phri: nosuch://: cannot open LCM"), std::string::npos) << no_lcm.err;
}

}  // namespace
}  // namespace phri
