// The driver core over a backend: what it writes in velocity mode (limits), start guard, stale
// plans, status fields (mode, refusal, limited bits) and its rate.
#include <gtest/gtest.h>

#include <cmath>

#include <phri/driver/driver_core.hpp>
#include <phri/task/task_file.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

// A kinematic velocity-mode arm (the JACO2's angular velocity mode, idealised): q += q̇_cmd Δt.
class VelocityArm : public ArmHardware {
 public:
  explicit VelocityArm(const Eigen::VectorXd& q) : q_(q), dq_(Eigen::VectorXd::Zero(q.size())) {}
  CommandMode commandMode() const override { return CommandMode::kVelocity; }
  double controlPeriod() const override { return 0.01; }
  JointState readState() override { return JointState{q_, dq_, {}}; }
  JointTorques readTorques() override { return JointTorques{Eigen::VectorXd::Zero(q_.size()), Eigen::VectorXd::Zero(q_.size())}; }
  void write(const Eigen::VectorXd& command) override {
    dq_ = command;
    q_ += 0.01 * command;
    ++writes;
  }
  Eigen::VectorXd q_, dq_;
  int writes = 0;
};

class DriverCoreTest : public ::testing::Test {
 protected:
  DriverCoreTest() : task_(loadTask(test::defaultTask())), arm_(task_.start) {}
  DriverCore make(DriverCoreConfig config) {
    config.status_rate = 50.0;
    return DriverCore(*task_.robot, arm_, config);
  }
  Task task_;
  VelocityArm arm_;
};

TEST_F(DriverCoreTest, VelocityCommandsStayInsideTheVelocityLimitsAndStatusSaysSo) {
  DriverCoreConfig config;
  DriverCore core = make(config);
  core.start(0);
  // A plan at exactly the velocity limit on joint 1, that the arm starts 0.05 rad behind: the
  // catch-up term would ask for more than the limit.
  const double vmax = task_.robot->movableJoint(0).limits.velocity;
  Trajectory traj;
  traj.times = Eigen::Vector2d(0.0, 1.0);
  traj.waypoints.resize(2, 7);
  traj.waypoints.row(0) = task_.start.transpose();
  traj.waypoints.row(1) = task_.start.transpose();
  traj.waypoints(1, 0) += 0.995 * vmax;
  arm_.q_[0] -= 0.05;
  ASSERT_FALSE(core.offerPlan(TimedPlan{1, 0, traj}, 0).has_value());
  double fastest = 0.0;
  int32_t limited = 0;
  for (int64_t t = 0; t < 2'000'000; t += core.periodUs()) {
    core.tick(t);
    for (int j = 0; j < 7; ++j) fastest = std::max(fastest, std::abs(arm_.dq_[j]) / task_.robot->movableJoint(j).limits.velocity);
    if (core.statusDue()) limited |= core.status(t).limited;
  }
  std::printf("[ measured ] velocity mode, plan at the limit: max |q̇_cmd| / limit %.4f\n", fastest);
  EXPECT_LE(fastest, 1.0);
  EXPECT_TRUE(limited & kLimitedVelocity);
  EXPECT_NEAR(arm_.q_[0], traj.waypoints(1, 0), 0.01);  // it still arrives
}

TEST_F(DriverCoreTest, VelocityCommandsNeverPushPastAPositionLimit) {
  DriverCore core = make({});
  // Joint 2 of the JACO2 has limits; put the arm on its upper limit and ask to hold above it.
  const JointLimits& l = task_.robot->movableJoint(1).limits;
  ASSERT_TRUE(l.has_position_limits);
  arm_.q_[1] = l.upper + 0.01;
  core.start(0);
  core.tick(0);
  EXPECT_LE(arm_.dq_[1], 0.0);
  EXPECT_TRUE(core.status(0).limited & kLimitedPosition);
}

TEST_F(DriverCoreTest, TheStartGuardRefusesPlansSoonAfterTheFirstStatus) {
  DriverCoreConfig config;
  config.control.start_guard = 0.5;
  DriverCore core = make(config);
  core.start(1'000'000);
  const auto early = core.offerPlan(TimedPlan{7, 1'200'000, task_.straightLine()}, 1'200'000);
  ASSERT_TRUE(early.has_value());
  EXPECT_NE(early->find("start guard"), std::string::npos) << *early;
  ArmStatus s = core.status(1'200'000);
  EXPECT_EQ(s.mode, ArmMode::kHolding);
  EXPECT_EQ(s.refused_plan_id, 7);
  EXPECT_NE(s.reason.find("start guard"), std::string::npos);
  EXPECT_FALSE(core.offerPlan(TimedPlan{8, 1'600'000, task_.straightLine()}, 1'600'000).has_value());
  s = core.status(1'600'000);
  EXPECT_EQ(s.mode, ArmMode::kTracking);
  EXPECT_EQ(s.reason, "");
  EXPECT_EQ(s.refused_plan_id, 7);
}

TEST_F(DriverCoreTest, StalePlansAreRefused) {
  DriverCoreConfig config;
  config.control.max_plan_age = 2.0;
  DriverCore core = make(config);
  core.start(0);
  const auto stale = core.offerPlan(TimedPlan{3, 10'000'000, task_.straightLine()}, 12'500'000);
  ASSERT_TRUE(stale.has_value());
  EXPECT_NE(stale->find("stale"), std::string::npos) << *stale;
}

TEST_F(DriverCoreTest, StatusComesAtItsRateWithIncreasingSeq) {
  DriverCore core = make({});  // 100 Hz control, 50 Hz status
  core.start(0);
  int due = 0;
  int64_t seq = -1;
  for (int k = 0; k < 100; ++k) {
    core.tick(k * core.periodUs());
    if (core.statusDue()) {
      ++due;
      const ArmStatus s = core.status(k * core.periodUs());
      EXPECT_EQ(s.seq, seq + 1);
      seq = s.seq;
    }
  }
  EXPECT_EQ(due, 50);
  EXPECT_EQ(arm_.writes, 100);
}

TEST_F(DriverCoreTest, RatesThatDoNotFitAreRefused) {
  DriverCoreConfig config;
  config.status_rate = 500.0;  // above the 100 Hz control rate
  test::expectInputError([&] { DriverCore core(*task_.robot, arm_, config); }, "arm driver", "status rate");
}

}  // namespace
}  // namespace phri
