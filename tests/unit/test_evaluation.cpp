// Run evaluation: arrival at the goal, the executed path, θ̂ path length, regret, and reading
// a recorded run back from an LCM log.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <phri/arm_status_t.hpp>

#include <phri/bus/lcm_arm.hpp>
#include <phri/bus/run_log_reader.hpp>
#include <phri/evaluation/run_summary.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

ArmStatus sample(int64_t utime, const Eigen::VectorXd& q, double speed = 0.0) {
  ArmStatus s;
  s.utime = utime;
  s.q = q;
  s.dq = Eigen::VectorXd::Constant(q.size(), speed);
  s.tau_measured = s.tau_external = Eigen::VectorXd::Zero(q.size());
  return s;
}

TEST(ArrivalDetector, ArrivesOnlyAfterHoldingStillAtTheGoal) {
  const Eigen::VectorXd goal = Eigen::VectorXd::Constant(3, 1.0);
  ArrivalDetector arrival(goal, {0.02, 0.02, 0.5});
  EXPECT_FALSE(arrival.observe(sample(0, Eigen::VectorXd::Zero(3))));
  EXPECT_FALSE(arrival.observe(sample(100'000, goal, 0.5)));       // at the goal but moving
  EXPECT_FALSE(arrival.observe(sample(200'000, goal)));            // still: the hold starts
  EXPECT_FALSE(arrival.observe(sample(600'000, goal.array() + 0.05)));  // drifts off: restarts
  EXPECT_FALSE(arrival.observe(sample(700'000, goal)));
  EXPECT_FALSE(arrival.observe(sample(1'100'000, goal)));
  EXPECT_TRUE(arrival.observe(sample(1'200'000, goal)));
  EXPECT_EQ(arrival.arrivalUtime(), 1'200'000);
}

TEST(ArrivalDetector, IgnoresMalformedAndOutOfOrderSamples) {
  const Eigen::VectorXd goal = Eigen::VectorXd::Zero(2);
  ArrivalDetector arrival(goal, {0.02, 0.02, 0.1});
  EXPECT_FALSE(arrival.observe(sample(1'000'000, goal)));
  EXPECT_FALSE(arrival.observe(sample(500'000, goal)));  // older: would complete the hold
  EXPECT_FALSE(arrival.observe(sample(2'000'000, Eigen::VectorXd::Zero(3))));  // wrong size
  ArmStatus nan = sample(2'000'000, goal);
  nan.q[0] = std::nan("");
  EXPECT_FALSE(arrival.observe(nan));
  EXPECT_TRUE(arrival.observe(sample(1'100'000, goal)));
  EXPECT_THROW(ArrivalDetector(Eigen::VectorXd::Constant(2, std::nan(""))), InputError);
  EXPECT_THROW(ArrivalDetector(goal, {0.0, 0.02, 0.5}), InputError);
}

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

TEST(RunSummary, ThetaPathSkipsRepublicationsAndPathEndsOnArrival) {
  const Task task = loadTask(test::sourcePath("deploy/tasks/study.yaml"));
  FeatureSet features = task.featureSet();
  const Eigen::VectorXd start = task.start, goal = *task.goal_joints;
  RunLog run;
  TimedPlan plan;
  plan.plan_id = 1;
  plan.start_utime = 1'000'000;
  plan.trajectory = task.straightLine();
  run.plans.push_back(plan);
  for (int k = 0; k <= 300; ++k) {  // 30 s at 10 Hz: moves over 20 s, then still at the goal
    const double s = std::clamp((k / 10.0 - 1.0) / 20.0, 0.0, 1.0);
    run.arm.push_back(sample(k * 100'000, start + s * (goal - start), s > 0.0 && s < 1.0 ? 0.1 : 0.0));
  }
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

TEST(RunLog, ReadsValidMessagesAndCountsMalformedOnes) {
  test::TempDir dir;
  const std::string path = dir.path("run.lcmlog");
  {
    lcm::LogFile log(path, "w");
    const phri::arm_status_t good = lcmio::toLcm(sample(5, Eigen::VectorXd::Zero(7)), std::vector<std::string>(7, "j"));
    std::vector<uint8_t> bytes(good.getEncodedSize());
    good.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    lcm::LogEvent event{};
    event.channel = "ARM_STATUS";
    event.data = bytes.data();
    event.datalen = static_cast<int32_t>(bytes.size());
    log.writeEvent(&event);
    event.datalen = 10;  // truncated
    log.writeEvent(&event);
    event.channel = "OTHER";
    log.writeEvent(&event);
  }
  const RunLog run = readRunLog(path, 7);
  EXPECT_EQ(run.arm.size(), 1u);
  EXPECT_EQ(run.arm[0].utime, 5);
  EXPECT_EQ(run.undecodable, 1);
  EXPECT_EQ(readRunLog(path, 6).undecodable, 2);  // the wrong joint count for this arm
  EXPECT_THROW(readRunLog(dir.path("missing.lcmlog"), 7), InputError);
}

TEST(RunReportCli, BadInputGivesOneLineErrors) {
  const std::string task = test::sourcePath("deploy/tasks/study.yaml");
  test::expectOneLineError(test::runCli("run-report --log /nonexistent.lcmlog --task " + task + " --theta-star table=1"),
                           "/nonexistent.lcmlog");
  test::expectOneLineError(test::runCli("run-report --log /nonexistent.lcmlog --task " + task), "--theta-star");
  test::expectOneLineError(test::runCli("run-report --log /x --task " + task + " --theta-star table"), "name=weight");
  test::expectOneLineError(test::runCli("wait-arrival --task /nonexistent.yaml"), "/nonexistent.yaml");
  // The person's config takes phri-human-sim's overrides.
  const std::string person = " --person " + test::sourcePath("deploy/config/human_sim.yaml");
  test::expectOneLineError(test::runCli("run-report --log /x --task " + task + person + " --person-set preset=nobody"),
                           "--set preset=nobody: ");
  test::expectOneLineError(test::runCli("run-report --log /x --task " + task + " --theta-star table=1 --person-set preset=a"),
                           "--person");
}

}  // namespace
}  // namespace phri
