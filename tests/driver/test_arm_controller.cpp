// The arm controller: which plans it accepts, the watchdog, the emergency stop, torque limits.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <phri/driver/arm_controller.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

constexpr int64_t kNow = 5'000'000;

class ArmControllerTest : public ::testing::Test {
 protected:
  ArmControllerTest()
      : task_(loadTask(test::defaultTask())),
        controller_(*task_.robot, {}, [this](const std::string& m) { events_.push_back(m); }) {
    controller_.reset(kNow, task_.start);
  }
  TimedPlan plan(int64_t id) const { return TimedPlan{id, kNow, task_.straightLine()}; }
  // Offers `p` and expects a refusal mentioning `words`, after which the arm holds.
  void expectRefused(const TimedPlan& p, const std::string& words, ArmMode after = ArmMode::kHolding) {
    const auto reason = controller_.offerPlan(p, kNow, task_.start);
    ASSERT_TRUE(reason.has_value()) << words;
    EXPECT_NE(reason->find(words), std::string::npos) << *reason;
    EXPECT_EQ(reason->find('\n'), std::string::npos);
    EXPECT_EQ(controller_.mode(), after) << *reason;
  }
  Task task_;
  std::vector<std::string> events_;
  ArmController controller_;
};

TEST_F(ArmControllerTest, AcceptsAValidPlan) {
  EXPECT_FALSE(controller_.offerPlan(plan(1), kNow, task_.start).has_value());
  EXPECT_EQ(controller_.mode(), ArmMode::kTracking);
  EXPECT_EQ(controller_.planId(), 1);
  EXPECT_NEAR(controller_.trajectoryTime(kNow + 2'500'000), 2.5, 1e-12);
}

TEST_F(ArmControllerTest, RefusesNonFinitePlans) {
  TimedPlan p = plan(1);
  p.trajectory.waypoints(3, 2) = std::numeric_limits<double>::quiet_NaN();
  expectRefused(p, "finite");
}

TEST_F(ArmControllerTest, RefusesMalformedPlans) {
  TimedPlan p = plan(1);
  p.trajectory.times[4] = p.trajectory.times[3];
  expectRefused(p, "plan 1");
  TimedPlan q = plan(2);
  q.trajectory.waypoints.conservativeResize(Eigen::NoChange, 6);
  expectRefused(q, "plan 2");
  TimedPlan r = plan(3);
  r.trajectory.joint_names = std::vector<std::string>(7, "elbow");
  expectRefused(r, "joint names");
}

TEST_F(ArmControllerTest, RefusesPlansOutsideThePositionLimits) {
  TimedPlan p = plan(1);
  p.trajectory.waypoints(20, 1) = 0.5;  // joint 2's lower limit is 0.82 rad
  expectRefused(p, "outside");
  expectRefused(p, "already refused");  // republishing it does not make it acceptable
}

TEST_F(ArmControllerTest, ARefusedPlanWhileTrackingStopsTheArm) {
  ASSERT_FALSE(controller_.offerPlan(plan(1), kNow, task_.start).has_value());
  TimedPlan bad = plan(2);
  bad.trajectory.waypoints(0, 0) = std::numeric_limits<double>::infinity();
  expectRefused(bad, "finite");
  EXPECT_EQ(controller_.planId(), -1);
  // A later good plan from the holding pose is accepted again.
  EXPECT_FALSE(controller_.offerPlan(plan(3), kNow, task_.start).has_value());
  EXPECT_EQ(controller_.mode(), ArmMode::kTracking);
}

TEST_F(ArmControllerTest, RefusesPlansFasterThanTheVelocityLimits) {
  TimedPlan p = plan(1);
  p.trajectory.waypoints(20, 0) += 0.4;  // 0.8 rad/s over 0.5 s, limit 0.628
  expectRefused(p, "rad/s");
}

TEST_F(ArmControllerTest, RefusesPlansThatStartAwayFromTheArm) {
  TimedPlan p = plan(1);
  p.trajectory.waypoints.array() += 0.3;  // the whole motion, shifted
  expectRefused(p, "from the arm");
}

TEST_F(ArmControllerTest, WhileAPushHoldsTheArmOffItsPlanAPlanGoingOnFromThePlanIsTaken) {
  ASSERT_FALSE(controller_.offerPlan(plan(1), kNow, task_.start).has_value());
  Eigen::VectorXd pushed = task_.start;
  pushed[1] += 0.15;  // held 0.15 rad off the plan at joint 2 by a person
  const int64_t later = kNow + 100'000;
  controller_.update(later, pushed, Eigen::VectorXd::Zero(7));
  TimedPlan from_plan = plan(2);  // the same motion, so it starts at the tracked set point
  EXPECT_FALSE(controller_.offerPlan(from_plan, later, pushed).has_value());
  EXPECT_EQ(controller_.mode(), ArmMode::kTracking);

  TimedPlan neither = plan(3);
  neither.trajectory.waypoints.col(1).array() -= 0.15;  // 0.30 from the arm, 0.15 from the plan
  const auto reason = controller_.offerPlan(neither, later, pushed);
  ASSERT_TRUE(reason.has_value());
  EXPECT_NE(reason->find("from the arm at joint 2 and 0.15"), std::string::npos) << *reason;
  EXPECT_NE(reason->find("from the tracked plan at joint 2"), std::string::npos) << *reason;
  EXPECT_EQ(controller_.mode(), ArmMode::kHolding);
  // Holding, only the arm counts: the plan that went on from the old set point is now refused.
  EXPECT_TRUE(controller_.offerPlan(plan(4), later, pushed).has_value());
}

TEST_F(ArmControllerTest, RefusesPlansThatAreOverOrTooFarAhead) {
  TimedPlan p = plan(1);
  p.start_utime = kNow - 30'000'000;
  expectRefused(p, "already over");
  TimedPlan q = plan(2);
  q.start_utime = kNow + 60'000'000;
  expectRefused(q, "future");
}

TEST_F(ArmControllerTest, DropsOutOfOrderPlansWithoutStopping) {
  ASSERT_FALSE(controller_.offerPlan(plan(5), kNow, task_.start).has_value());
  expectRefused(plan(4), "out of order", ArmMode::kTracking);
  // The same plan again is a refresh, not a restart.
  TimedPlan again = plan(5);
  again.start_utime += 1'000'000;
  EXPECT_FALSE(controller_.offerPlan(again, kNow + 1'000'000, task_.start).has_value());
  EXPECT_NEAR(controller_.trajectoryTime(kNow + 1'000'000), 1.0, 1e-12);
}

TEST_F(ArmControllerTest, WatchdogHoldsWhenTheCommanderGoesQuiet) {
  ASSERT_FALSE(controller_.offerPlan(plan(1), kNow, task_.start).has_value());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  // Heartbeats every second keep it tracking ...
  for (int s = 1; s <= 5; ++s) {
    controller_.commandAlive(kNow + s * 1'000'000);
    controller_.update(kNow + s * 1'000'000 + 500'000, task_.start, zero);
    ASSERT_EQ(controller_.mode(), ArmMode::kTracking) << s;
  }
  // ... and 3 s of silence stops it, holding where the arm is.
  Eigen::VectorXd here = task_.start;
  here[0] += 0.01;
  controller_.update(kNow + 8'000'001, here, zero);
  EXPECT_EQ(controller_.mode(), ArmMode::kHolding);
  EXPECT_LT((controller_.setpoint() - here).norm(), 1e-12);
  EXPECT_NE(events_.back().find("watchdog"), std::string::npos);
}

TEST_F(ArmControllerTest, EstopLatchesUntilReleased) {
  ASSERT_FALSE(controller_.offerPlan(plan(1), kNow, task_.start).has_value());
  controller_.setEstop(true, kNow + 100, task_.start, "test");
  EXPECT_EQ(controller_.mode(), ArmMode::kEstop);
  expectRefused(plan(2), "emergency stop", ArmMode::kEstop);
  controller_.update(kNow + 60'000'000, task_.start, Eigen::VectorXd::Zero(7));  // no watchdog way out
  EXPECT_EQ(controller_.mode(), ArmMode::kEstop);
  controller_.setEstop(false, kNow + 200, task_.start, "test");
  EXPECT_EQ(controller_.mode(), ArmMode::kHolding);
}

TEST_F(ArmControllerTest, ClampsTorqueToTheEffortLimits) {
  Eigen::VectorXd far = task_.start;
  far.array() += 1.0;  // 120 N·m of stiffness on joint 1, whose limit is 40
  const Eigen::VectorXd tau = controller_.update(kNow, far, Eigen::VectorXd::Zero(7));
  for (int j = 0; j < 7; ++j) {
    EXPECT_LE(std::abs(tau[j]), task_.robot->movableJoint(j).limits.effort + 1e-12) << j;
  }
  EXPECT_NEAR(std::abs(tau[0]), 40.0, 1e-12);
}

TEST_F(ArmControllerTest, BrakesSpeedAboveTheVelocityLimit) {
  Eigen::VectorXd fast = Eigen::VectorXd::Zero(7), slow = Eigen::VectorXd::Zero(7);
  fast[6] = 1.2;  // limit 0.838 rad/s; below the overspeed stop's 1.5 ×
  slow[6] = 0.8;
  const double brake_fast = controller_.update(kNow, task_.start, fast)[6];
  const double brake_slow = controller_.update(kNow, task_.start, slow)[6];
  const double gravity = controller_.update(kNow, task_.start, Eigen::VectorXd::Zero(7))[6];
  const double d = controller_.config().damping[6];
  EXPECT_NEAR(brake_slow - gravity, -d * 0.8, 1e-3);
  EXPECT_LT(brake_fast - gravity, -d * 1.2 - 0.5 * d);
  EXPECT_EQ(controller_.mode(), ArmMode::kIdle);
}

TEST_F(ArmControllerTest, AJointFarPastItsVelocityLimitLatchesTheEstopWhereTheArmIs) {
  ASSERT_FALSE(controller_.offerPlan(plan(1), kNow, task_.start).has_value());
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(7);
  dq[6] = -1.4 * 0.837758041;  // braked, not stopped
  controller_.update(kNow + 10'000, task_.start, dq);
  EXPECT_EQ(controller_.mode(), ArmMode::kTracking);

  dq[6] = -15.7;  // a push beyond joint 7's 20 N·m effort spins the wrist
  Eigen::VectorXd q = task_.start;
  q[6] -= 0.1;
  controller_.update(kNow + 20'000, q, dq);
  controller_.update(kNow + 25'000, q, dq);
  EXPECT_EQ(controller_.mode(), ArmMode::kTracking);  // a spike of 5 ms does not count
  controller_.update(kNow + 26'000, q, Eigen::VectorXd::Zero(7));
  controller_.update(kNow + 27'000, q, dq);
  controller_.update(kNow + 36'000, q, dq);
  EXPECT_EQ(controller_.mode(), ArmMode::kTracking);  // nor two of them with a slow step between
  controller_.update(kNow + 37'000, q, dq);
  EXPECT_EQ(controller_.mode(), ArmMode::kEstop);  // 10 ms above
  EXPECT_NE(controller_.reason().find("overspeed, joint j2s7s300_joint_7 at -15.70 rad/s (limit 0.84"), std::string::npos)
      << controller_.reason();
  EXPECT_EQ(controller_.reason().find('\n'), std::string::npos);
  expectRefused(plan(2), "emergency stop", ArmMode::kEstop);

  // While still that fast it holds wherever the arm has got to, not where it was.
  q[6] -= 0.2;
  controller_.update(kNow + 38'000, q, dq);
  EXPECT_DOUBLE_EQ(controller_.setpoint()[6], q[6]);
  // Once slower it holds the last such place, until released.
  const double stopped_at = q[6];
  q[6] -= 0.05;
  controller_.update(kNow + 40'000, q, Eigen::VectorXd::Zero(7));
  EXPECT_DOUBLE_EQ(controller_.setpoint()[6], stopped_at);
  controller_.setEstop(false, kNow + 50'000, q, "operator");
  EXPECT_EQ(controller_.mode(), ArmMode::kHolding);
}

TEST_F(ArmControllerTest, TheOverspeedStopActsInVelocityModeToo) {
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(7);
  dq[0] = 2.0 * 0.6283185307;
  controller_.velocityCommand(kNow, task_.start, dq);
  const Eigen::VectorXd command = controller_.velocityCommand(kNow + 10'000, task_.start, dq);
  EXPECT_EQ(controller_.mode(), ArmMode::kEstop);
  EXPECT_NE(controller_.reason().find("overspeed, joint j2s7s300_joint_1"), std::string::npos) << controller_.reason();
  EXPECT_LT(command.cwiseAbs().maxCoeff(), 1e-9);  // held where it is
}

TEST(ArmControllerOverspeed, OffAtZeroAndRefusedWithinTheLimits) {
  const Task task = loadTask(test::defaultTask());
  ArmControllerConfig off;
  off.overspeed_stop = 0.0;
  ArmController controller(*task.robot, off);
  controller.reset(kNow, task.start);
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(7);
  dq[0] = 20.0;
  controller.update(kNow, task.start, dq);
  EXPECT_EQ(controller.mode(), ArmMode::kIdle);

  ArmControllerConfig bad;
  bad.overspeed_stop = 0.9;
  try {
    ArmController refused(*task.robot, bad);
    FAIL() << "overspeed_stop 0.9 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("overspeed_stop 0.9 is neither 0 (off) nor above 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace phri
