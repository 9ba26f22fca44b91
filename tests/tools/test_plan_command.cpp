// Black-box tests of `phri plan`.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <phri/formats/trajectory_file.hpp>
#include "planning_support.hpp"

namespace phri {
namespace {

using test::kGoal;
using test::kInTable;
using test::kStart;
using test::list;
using test::vec;
using test::writeTask;

TEST(PlanCli, WritesTheTrajectoryAndAJsonReport) {
  test::TempDir dir;
  const std::string out = dir.path("plan.json");
  const auto result = test::runCli("plan --task " + test::defaultTask() + " --theta 1,0.2,0,0,0,0 --out " + out);
  ASSERT_EQ(result.exit_code, 0) << result.err << result.out;
  const auto report = nlohmann::json::parse(result.out);
  // The SQP's 40 steps per penalty level may end the descent to the table before it converges
  // (57 steps here): a usable plan either way, and the report says which.
  const std::string status = report["status"];
  EXPECT_TRUE(status == "converged" || status == "iteration_limit") << status;
  EXPECT_TRUE(report["usable"].get<bool>());
  for (const char* key : {"iterations", "time_ms", "min_clearance", "max_violation", "ipopt_iterations"}) {
    EXPECT_TRUE(report.contains(key)) << key;
  }
  const Trajectory plan = readTrajectoryFile(out);
  EXPECT_EQ(plan.numWaypoints(), 41);
  // Warm start from it.
  const auto again = test::runCli("plan --task " + test::defaultTask() + " --theta 1,0.2,0,0,0,0 --init " + out);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_LE(nlohmann::json::parse(again.out)["ipopt_iterations"].get<int>(), report["ipopt_iterations"].get<int>());
}

TEST(PlanCli, BadInputIsOneLineAndExitCode2) {
  test::TempDir dir;
  test::expectOneLineError(test::runCli("plan --task " + test::defaultTask() + " --theta 1,2"), "--theta");
  test::expectOneLineError(test::runCli("plan --task " + test::defaultTask() + " --theta 1,x,0,0,0,0"), "--theta");
  test::expectOneLineError(test::runCli("plan --task " + test::defaultTask() + " --init " + dir.path("missing.json")), "missing.json");
  test::expectOneLineError(test::runCli("plan --task " + test::defaultTask() + " --mode fast"), "--mode");
  const std::string bad_option = writeTask(dir, kStart, "goal: " + list(kGoal), "", "  trust_shrink: 2\n");
  test::expectOneLineError(test::runCli("plan --task " + bad_option), "trust_shrink");
  const std::string unknown = writeTask(dir, kStart, "goal: " + list(kGoal), "", "  margn: 0.1\n");
  test::expectOneLineError(test::runCli("plan --task " + unknown), "margn");
  const std::string below = writeTask(dir, vec({1.8186, 0.1, 0.0663, 1.7767, 3.9130, 3.7856, 5.4245}), "goal: " + list(kGoal));
  test::expectOneLineError(test::runCli("plan --task " + below), "limits");
}

TEST(PlanCli, StartInCollisionExitsNonZeroWithItsStatus) {
  test::TempDir dir;
  const auto result = test::runCli("plan --task " + writeTask(dir, kInTable, "goal: " + list(kGoal)));
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_EQ(nlohmann::json::parse(result.out)["status"], "start_in_collision");
}

}  // namespace
}  // namespace phri
