// Run summaries: the executed path, θ̂ path length, regret.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include <phri/evaluation/run_summary.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/error.hpp>
#include "arm_status_support.hpp"
#include "test_support.hpp"

namespace phri {
namespace {

using test::sample;

TEST(RunMetrics, ThetaPathLengthSumsTheSteps) {
  EXPECT_DOUBLE_EQ(thetaPathLength({}), 0.0);
  EXPECT_DOUBLE_EQ(thetaPathLength({Eigen::Vector2d(0, 0)}), 0.0);
  EXPECT_DOUBLE_EQ(thetaPathLength({Eigen::Vector2d(0, 0), Eigen::Vector2d(3, 4), Eigen::Vector2d(3, 3)}), 6.0);
}

TEST(RunMetrics, ArmPathTakesTheLastSampleAtOrBeforeEachWaypointTime) {
  std::vector<ArmStatus> arm;
  for (int k = 0; k <= 30; ++k) arm.push_back(sample(k * 100'000, Eigen::VectorXd::Constant(1, k)));
  const Eigen::MatrixXd path = sampleArmPath(arm, 50'000, 2'050'000, 0.5);
  ASSERT_EQ(path.rows(), 5);
  EXPECT_EQ(path(0, 0), 0);
  EXPECT_EQ(path(1, 0), 5);
  EXPECT_EQ(path(4, 0), 20);
  EXPECT_THROW(sampleArmPath(arm, -1, 1'000'000, 0.5), InputError);
}

TEST(RunMetrics, RegretOverThePersonsFeatures) {
  const std::vector<std::string> names{"efficiency", "table", "cup"};
  const Eigen::Vector3d actual(1.0, 12.0, 5.0), ideal(0.5, 10.0, 9.0);
  const Regret r = regret({{"table", 2.0}}, names, actual, ideal);
  EXPECT_DOUBLE_EQ(r.feature.at("table"), 2.0);
  EXPECT_EQ(r.feature.count("cup"), 0u);
  EXPECT_DOUBLE_EQ(r.feature_total, 2.0);
  EXPECT_DOUBLE_EQ(r.cost, 4.0);
  EXPECT_THROW(regret({{"laptop", 1.0}}, names, actual, ideal), InputError);
}

/// A run of the task's straight line from 1 s on: 30 s at 10 Hz, moving over 20 s, then still
/// at the goal.
RunLog straightRun(const Task& task) {
  const Eigen::VectorXd start = task.start, goal = *task.goal_joints;
  RunLog run;
  TimedPlan plan;
  plan.plan_id = 1;
  plan.start_utime = 1'000'000;
  plan.trajectory = task.straightLine();
  run.plans.push_back(plan);
  for (int k = 0; k <= 300; ++k) {
    const double s = std::clamp((k / 10.0 - 1.0) / 20.0, 0.0, 1.0);
    run.arm.push_back(sample(k * 100'000, start + s * (goal - start), s > 0.0 && s < 1.0 ? 0.1 : 0.0));
  }
  return run;
}

TEST(RunSummary, ThetaPathSkipsRepublicationsAndPathEndsOnArrival) {
  const Task task = loadTask(test::sourcePath("deploy/tasks/study.yaml"));
  FeatureSet features = task.featureSet();
  const Eigen::VectorXd goal = *task.goal_joints;
  RunLog run = straightRun(task);
  ThetaState theta;
  theta.features = {"table"};
  for (const double value : {0.0, 0.0, 0.4, 0.4, 0.1}) {  // seq 0, 0 again, 1, 1 again, 2
    theta.theta = Eigen::VectorXd::Constant(1, value);
    if (!run.thetas.empty() && run.thetas.back().theta[0] != value) ++theta.seq;
    run.thetas.push_back(theta);
  }
  BetaReport report;
  for (const int seq : {0, 1, 1}) {
    report.interaction_seq = seq;
    run.estimates.push_back(report);
  }
  const RunSummary s = summariseRun(run, features, goal, task.duration, task.waypoint_spacing, "run");
  EXPECT_EQ(s.interactions, 2);
  ASSERT_EQ(s.theta_path.size(), 3u);
  EXPECT_NEAR(s.theta_path_length, 0.7, 1e-12);
  ASSERT_TRUE(s.arrival_utime.has_value());
  EXPECT_NEAR(1e-6 * static_cast<double>(*s.arrival_utime), 21.5, 0.11);  // at the goal from 21 s, held 0.5 s
  EXPECT_EQ(s.executed.rows(), task.straightLine().numWaypoints() + 1);   // 20.5 s at 0.5 s
  EXPECT_NEAR(s.phi_executed[features.find("table")], features.evaluate(task.straightLine().waypoints)[features.find("table")],
              0.05 * std::abs(features.evaluate(task.straightLine().waypoints)[features.find("table")]));
  EXPECT_THROW(summariseRun(RunLog{}, features, goal, 20.0, 0.5, "empty.lcmlog"), InputError);
}

// The operator reads from the summary whether the robot thought it was being corrected for
// something it cannot represent, and whether it changed its mind.
TEST(RunSummary, MisspecificationAlarmsAreRaisedClearedAndEndedByANewTask) {
  const Task task = loadTask(test::sourcePath("deploy/tasks/study.yaml"));
  FeatureSet features = task.featureSet();
  RunLog run = straightRun(task);
  // (interaction seq, pushes of the task, alarm): raised at push 2, a copy of that verdict,
  // cleared at push 3, raised again at push 4; a new task (push 1) ends it; raised at its push 2.
  const std::vector<std::tuple<int, int, bool>> verdicts = {{1, 1, false}, {2, 2, true}, {2, 2, true}, {3, 3, false},
                                                            {4, 4, true},  {5, 1, false}, {6, 2, true}};
  for (const auto& [seq, pushes, alarm] : verdicts) {
    MisspecificationReport report;
    report.interaction_seq = seq;
    report.verdict.pushes = pushes;
    report.verdict.alarm = alarm;
    report.verdict.suggestion = seq < 5 ? "human" : "table";
    run.verdicts.push_back(report);
  }
  const RunSummary s = summariseRun(run, features, *task.goal_joints, task.duration, task.waypoint_spacing, "run");
  ASSERT_EQ(s.alarms.size(), 3u);
  EXPECT_EQ(s.alarms[0].raised_at_push, 2);
  EXPECT_EQ(s.alarms[0].suggestion, "human");
  EXPECT_EQ(s.alarms[0].cleared_at_push, std::optional<int>(3));
  EXPECT_EQ(s.alarms[1].raised_at_push, 4);
  EXPECT_FALSE(s.alarms[1].cleared_at_push.has_value());  // the task ended first
  EXPECT_EQ(s.alarms[2].raised_at_push, 2);
  EXPECT_EQ(s.alarms[2].suggestion, "table");
  EXPECT_FALSE(s.alarms[2].cleared_at_push.has_value());
  run.verdicts.clear();
  EXPECT_TRUE(summariseRun(run, features, *task.goal_joints, task.duration, task.waypoint_spacing, "run").alarms.empty());
}

}  // namespace
}  // namespace phri
