#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <cstdio>
#include <iostream>
#include <limits>

#include <phri/config/planner_options_file.hpp>
#include <phri/planning/planner.hpp>
#include <phri/sim/simulated_arm.hpp>
#include <phri/task/task_file.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

constexpr int64_t kStart = 1'000'000'000;  // µs; an arbitrary clock origin

class SimulatedArmTest : public ::testing::Test {
 protected:
  SimulatedArmTest() : task_(loadTask(test::defaultTask())) { config_.initial_q = task_.start; }
  const RobotModel& robot() const { return *task_.robot; }
  TimedPlan straightPlan(int64_t id, int64_t start_utime) const {
    return TimedPlan{id, start_utime, task_.straightLine()};
  }
  // The planner's plan for a strong table preference (θ_table = 1): it bends the hand down
  // toward the table and runs joints at their velocity limits.
  Trajectory strongTablePlan() const {
    Planner planner(task_, loadPlannerOptions(test::defaultTask()));
    PlanRequest request = planner.defaultRequest();
    request.theta[task_.featureSet().find("table")] = 1.0;
    const PlanResult plan = planner.plan(request);
    EXPECT_TRUE(plan.usable) << plan.message;
    return plan.trajectory;
  }
  static void run(SimulatedArm& arm, double seconds) {
    const int steps = static_cast<int>(std::lround(seconds * 1e6 / static_cast<double>(arm.stepPeriodUs())));
    for (int i = 0; i < steps; ++i) arm.step();
  }
  Task task_;
  SimulatedArmConfig config_;
};

TEST_F(SimulatedArmTest, HoldsAPoseUnderGravity) {
  SimulatedArm arm(robot(), config_, kStart);
  double drift = 0.0;
  for (int i = 0; i < 10000; ++i) {  // 10 s
    arm.step();
    drift = std::max(drift, (arm.physics().q() - task_.start).cwiseAbs().maxCoeff());
  }
  std::printf("[ measured ] hold drift over 10 s: %.3g rad\n", drift);
  EXPECT_LT(drift, 1e-3);
  EXPECT_EQ(arm.status().mode, ArmMode::kIdle);
}

TEST_F(SimulatedArmTest, WithoutGravityCompensationTheArmSags) {
  // Shows the hold test above measures the compensation, not a stiff arm.
  config_.control.gravity_compensation = false;
  SimulatedArm arm(robot(), config_, kStart);
  run(arm, 2.0);
  EXPECT_GT((arm.physics().q() - task_.start).cwiseAbs().maxCoeff(), 1e-2);
}

TEST_F(SimulatedArmTest, TracksATwentySecondPlanWithinTwoCentiradians) {
  SimulatedArm arm(robot(), config_, kStart);
  const TimedPlan plan = straightPlan(1, kStart);
  ASSERT_FALSE(arm.offerPlan(plan).has_value());
  double worst = 0.0;
  while (arm.utime() < kStart + 20'000'000) {
    arm.step();
    if (arm.utime() % 1'000'000 == 0) arm.commandAlive();  // the planner's 1 Hz heartbeat
    if (arm.statusDue()) {
      const ArmStatus s = arm.status();
      ASSERT_EQ(s.mode, ArmMode::kTracking);
      EXPECT_EQ(s.plan_id, 1);
      worst = std::max(worst, (plan.trajectory.positionAt(s.trajectory_time) - s.q).cwiseAbs().maxCoeff());
    }
  }
  std::printf("[ measured ] worst tracking error over the 20 s plan: %.4f rad\n", worst);
  EXPECT_LT(worst, 0.02);
  run(arm, 0.5);
  const ArmStatus end = arm.status();
  EXPECT_EQ(end.mode, ArmMode::kIdle);
  EXPECT_EQ(end.plan_id, -1);
  EXPECT_LT((end.q - task_.goal_joints.value()).cwiseAbs().maxCoeff(), 0.02);
}

// A curved, planner-like plan: every joint on its own sinusoid, 41 waypoints 0.5 s apart, up to
// 72% of the velocity limits. It passes joint 2 = π and joint 6 = π, where two joint axes align
// and one light link is driven by two joints.
Trajectory curvedPlan(const Task& task) {
  Trajectory traj = task.straightLine();
  for (int w = 0; w < traj.numWaypoints(); ++w) {
    const double t = traj.times[w];
    for (int j = 0; j < 7; ++j) {
      const double vmax = 0.8 * task.robot->movableJoint(j).limits.velocity;
      const double omega = 2 * M_PI / (6.0 + j);  // rad/s; speed amplitude = amplitude·ω
      traj.waypoints(w, j) = task.start[j] + 0.9 * (vmax / omega) * std::sin(omega * t);
    }
  }
  return traj;
}

// Worst |q − plan| over 20 s; `fastest` (optional) gets the largest measured |q̇| / velocity limit.
double worstTrackingError(SimulatedArm& arm, const Trajectory& traj, int64_t start, double* fastest = nullptr) {
  EXPECT_FALSE(arm.offerPlan(TimedPlan{1, start, traj}).has_value());
  double worst = 0.0;
  if (fastest) *fastest = 0.0;
  while (arm.utime() < start + 20'000'000) {
    arm.step();
    if (arm.utime() % 1'000'000 == 0) arm.commandAlive();
    if (!arm.statusDue()) continue;
    const ArmStatus s = arm.status();
    EXPECT_EQ(s.mode, ArmMode::kTracking);
    worst = std::max(worst, (traj.positionAt(s.trajectory_time) - s.q).cwiseAbs().maxCoeff());
    for (int j = 0; fastest && j < s.dq.size(); ++j) {
      *fastest = std::max(*fastest, std::abs(s.dq[j]) / arm.model().movableJoint(j).limits.velocity);
    }
  }
  return worst;
}

TEST_F(SimulatedArmTest, TracksACurvedPlanThroughAlignedAxisPoses) {
  SimulatedArm arm(robot(), config_, kStart);
  const double worst = worstTrackingError(arm, curvedPlan(task_), kStart);
  std::printf("[ measured ] worst tracking error over the curved 20 s plan: %.4f rad\n", worst);
  EXPECT_LT(worst, 0.02);
}

TEST_F(SimulatedArmTest, ExplicitPdDivergesThereWhichIsWhyStablePdIsOn) {
  config_.stable_pd = false;
  config_.control.overspeed_stop = 0.0;  // which would stop the diverging arm
  SimulatedArm arm(robot(), config_, kStart);
  EXPECT_GT(worstTrackingError(arm, curvedPlan(task_), kStart), 0.1);
}

// An arm thrown far past its velocity limits (as a push beyond the wrist's effort limits left
// it in the simulated study) and then let go: the largest joint speed relative to its limit
// after `settle` s, over three directions at 10 and 20 × the speed pattern's size.
double worstSpeedAfterAThrow(const Task& task, const SimulatedArmConfig& config, double settle) {
  const std::vector<std::vector<double>> directions = {
      {0.3, -0.5, 0.7, 0.4, -0.6, 0.5, -1.0}, {-0.2, 0.4, 0.1, -0.6, 0.9, -0.3, 0.6}, {0, 0, 0, 0, 0.5, 0.8, -1.0}};
  double worst = 0.0;
  for (double scale : {10.0, 20.0}) {
    for (const auto& direction : directions) {
      SimulatedArm arm(*task.robot, config, kStart);
      arm.physics().setState(task.start, scale * Eigen::Map<const Eigen::VectorXd>(direction.data(), 7));
      const int64_t end = kStart + 3'000'000;
      while (arm.utime() < end) {
        arm.step();
        if (arm.utime() < kStart + static_cast<int64_t>(settle * 1e6)) continue;
        const Eigen::VectorXd dq = arm.physics().dq();
        for (int j = 0; j < 7; ++j) worst = std::max(worst, std::abs(dq[j]) / task.robot->movableJoint(j).limits.velocity);
      }
    }
  }
  return worst;
}

TEST_F(SimulatedArmTest, AnArmThrownFarPastItsVelocityLimitsStopsAndStaysStopped) {
  const double worst = worstSpeedAfterAThrow(task_, config_, 0.5);
  std::printf("[ measured ] worst speed 0.5–3 s after a throw: %.3f × the limit\n", worst);
  EXPECT_LT(worst, 1.0);
}

TEST_F(SimulatedArmTest, WithoutTheOverspeedStopTheEffortClampedImpedanceChattersAfterAThrow) {
  // Shows the test above measures the stop: pulled back at full effort to where it was, the arm
  // passes its limits again long after the throw.
  config_.control.overspeed_stop = 0.0;
  EXPECT_GT(worstSpeedAfterAThrow(task_, config_, 0.5), 1.5);
}

/// Over the arm's next `seconds`, stepped: the largest |q̇| / velocity limit of any joint after
/// any physics step, and how many steps end with a joint past its limit.
std::pair<double, int> fastestOver(SimulatedArm& arm, double seconds, const std::function<void()>& each_step = {}) {
  double fastest = 0.0;
  int steps_past = 0;
  const int64_t end = arm.utime() + static_cast<int64_t>(seconds * 1e6);
  while (arm.utime() < end) {
    arm.step();
    if (each_step) each_step();
    double step_fastest = 0.0;
    for (int j = 0; j < arm.model().dof(); ++j) {
      step_fastest = std::max(step_fastest, std::abs(arm.physics().dq()[j]) / arm.model().movableJoint(j).limits.velocity);
    }
    fastest = std::max(fastest, step_fastest);
    steps_past += step_fastest > 1.0;
  }
  return {fastest, steps_past};
}

TEST_F(SimulatedArmTest, AnArmLetGoFarFromItsSetPointReturnsWithoutAnEmergencyStop) {
  // As when a person who held the compliant arm 0.3–0.6 rad off on every joint lets go at once.
  // The governor and the effort limits are solved together (ArmController), so only the first
  // few ms pass the velocity limit: where every joint pulls at full effort, the light wrist has
  // no torque left to be held with. Clamping the torques after the governor instead kept a
  // joint past its limit for 164–662 of those steps, and the stop's overspeed_time is 10 ms.
  const std::vector<std::vector<double>> directions = {
      {0.3, -0.5, 0.7, 0.4, -0.6, 0.5, -1.0}, {-0.2, 0.4, 0.1, -0.6, 0.9, -0.3, 0.6}, {1, 1, 1, 1, 1, 1, 1}};
  for (double away : {0.3, 0.6}) {
    for (const auto& direction : directions) {
      SimulatedArm arm(robot(), config_, kStart);
      const Eigen::VectorXd offset = away * Eigen::Map<const Eigen::VectorXd>(direction.data(), 7);
      arm.physics().setState(robot().clampToPositionLimits(task_.start + offset), Eigen::VectorXd::Zero(7));
      const auto [fastest, steps_past] = fastestOver(arm, 4.0);
      std::printf("[ measured ] let go %.1f rad away: fastest %.3f × the limit, %d ms past it\n", away, fastest, steps_past);
      EXPECT_LE(steps_past, 10) << away;
      EXPECT_EQ(arm.status().mode, ArmMode::kIdle) << away << ": " << arm.status().reason;
      EXPECT_LT((arm.physics().q() - task_.start).cwiseAbs().maxCoeff(), 1e-3) << away;
    }
  }
}

TEST_F(SimulatedArmTest, AnEndEffectorWrenchShowsUpAsJacobianTransposeWithinTheNoise) {
  const double sigma = 0.05;
  config_.sensor_noise = Eigen::VectorXd::Constant(7, sigma);
  config_.sensor_bias = Eigen::VectorXd::LinSpaced(7, -0.3, 0.3);
  SimulatedArm arm(robot(), config_, kStart);
  TimedWrench w;
  w.link = "j2s7s300_end_effector";
  w.point = Eigen::Vector3d(0.0, 0.0, 0.01);
  w.force = Eigen::Vector3d(3.0, -4.0, -10.0);
  w.torque = Eigen::Vector3d(0.2, 0.0, -0.1);
  w.duration = 3.0;
  ASSERT_FALSE(arm.applyWrench(w).has_value());
  ForwardKinematics fk(robot());
  const int link = robot().linkIndex(w.link);
  Jacobian j;
  Eigen::Matrix<double, 6, 1> wrench;
  wrench << w.force, w.torque;
  double worst = 0.0, sum_sq = 0.0;
  int samples = 0;
  for (int i = 0; i < 2000; ++i) {
    arm.step();
    if (!arm.statusDue()) continue;
    const ArmStatus s = arm.status();
    fk.update(s.q);
    fk.worldPointJacobian(link, fk.linkPose(link) * w.point, j);
    const Eigen::VectorXd residual = s.tau_external - (j.transpose() * wrench + config_.sensor_bias);
    worst = std::max(worst, residual.cwiseAbs().maxCoeff());
    sum_sq += residual.squaredNorm();
    samples += 7;
  }
  std::printf("[ measured ] tau_external - J^T w: rms %.4f N m (noise sigma %.2f), max %.4f\n",
              std::sqrt(sum_sq / samples), sigma, worst);
  EXPECT_LT(worst, 5 * sigma);
  EXPECT_NEAR(std::sqrt(sum_sq / samples), sigma, 0.2 * sigma);  // the residual is the noise
  // The push really acts in Bullet: at rest the impedance balances it, K(q_d − q) = −Jᵀw.
  const ArmStatus s = arm.status();
  fk.update(s.q);
  fk.worldPointJacobian(link, fk.linkPose(link) * w.point, j);
  const Eigen::VectorXd deflection = s.q - task_.start;
  const Eigen::VectorXd predicted = arm.controller().config().stiffness.cwiseInverse().cwiseProduct(j.transpose() * wrench);
  EXPECT_LT((deflection - predicted).cwiseAbs().maxCoeff(), 0.1 * predicted.cwiseAbs().maxCoeff())
      << deflection.transpose() << "\n" << predicted.transpose();
  // After its duration the wrench is gone.
  run(arm, 1.5);
  EXPECT_LT((arm.externalTorque()).norm(), 1e-12);
}

TEST_F(SimulatedArmTest, RefusesBadWrenches) {
  SimulatedArm arm(robot(), config_, kStart);
  TimedWrench w;
  w.link = "no_such_link";
  w.duration = 1.0;
  EXPECT_NE(arm.applyWrench(w).value_or("").find("no link"), std::string::npos);
  w.link = "j2s7s300_link_7";
  w.force.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(arm.applyWrench(w).has_value());
  w.force.x() = 1.0;
  w.utime = 100;
  EXPECT_FALSE(arm.applyWrench(w).has_value());
  w.utime = 50;
  EXPECT_NE(arm.applyWrench(w).value_or("").find("out of order"), std::string::npos);
}

TEST_F(SimulatedArmTest, JointLimitsHoldAgainstTheMotor) {
  // Joint 2 driven hard past its lower limit by its own motor: Bullet's limit constraint stops it.
  SimulatedArm arm(robot(), config_, kStart);
  BulletArm& physics = arm.physics();
  const double lower = robot().movableJoint(1).limits.lower;
  Eigen::VectorXd q = task_.start;
  q[1] = lower + 0.05;
  physics.setState(q, Eigen::VectorXd::Zero(7));
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(7);
  tau[1] = -80.0;
  double lowest = q[1];
  for (int i = 0; i < 500; ++i) {
    physics.step(1e-3, tau);
    lowest = std::min(lowest, physics.q()[1]);
  }
  EXPECT_GT(lowest, lower - 0.01);
  EXPECT_LT(physics.q()[1], lower + 0.01);  // it did reach the stop
}

}  // namespace
}  // namespace phri

namespace phri {
namespace {

// The figure on real planner output: the plan for a strong table preference
// (θ_table = 1) bends the hand down toward the table and runs joints at their velocity limits,
// stepping velocity at waypoints. Without the acceleration feed-forward the compliant impedance
// law lagged each step (0.038 rad measured); with it, 0.016 rad. Catching up on that lag
// overshot the velocity limit (1.07 × measured); the velocity governor keeps the arm at most at
// the limit, for 0.017 rad.
TEST_F(SimulatedArmTest, TracksAPlannedTrajectory) {
  const Trajectory plan = strongTablePlan();
  ASSERT_FALSE(HasFailure());
  SimulatedArm arm(robot(), config_, kStart);
  double fastest = 0.0;
  const double worst = worstTrackingError(arm, plan, kStart, &fastest);
  std::printf("[ measured ] worst tracking error over the planned 20 s trajectory (θ_table = 1): %.4f rad, "
              "max |q̇| / velocity limit %.4f\n", worst, fastest);
  EXPECT_LT(worst, 0.02);
  EXPECT_LE(fastest, 1.0);  // the velocity governor: at the limit, never past it
}

// A new plan that starts 0.09 rad from the tracked one on every joint (the driver takes plans
// up to 0.1 rad away, e.g. one planned from a stale state) steps the set point while the arm runs
// at its velocity limits. The spring then pulls far harder than usual: with the governor's
// damper of finite gain joint 7 ran at 1.002 × its limit, and with the torques clamped after
// the governor a shoulder joint at its effort sent the wrist to 2.9 × (at 11 s). Held exactly
// and solved with the effort limits, no joint passes its limit after any physics step.
TEST_F(SimulatedArmTest, APlanSwitchThatStepsTheSetPointKeepsEveryJointWithinItsVelocityLimits) {
  const Trajectory plan = strongTablePlan();
  ASSERT_FALSE(HasFailure());
  for (double at : {5.0, 11.0}) {
    for (double shift : {0.09, -0.09}) {
      SimulatedArm arm(robot(), config_, kStart);
      ASSERT_FALSE(arm.offerPlan(TimedPlan{1, kStart, plan}).has_value());
      const auto alive = [&] {
        if (arm.utime() % 1'000'000 == 0) arm.commandAlive();
      };
      fastestOver(arm, at, alive);
      Trajectory shifted = plan;
      shifted.waypoints.array() += shift;
      ASSERT_FALSE(arm.offerPlan(TimedPlan{2, kStart, shifted}).has_value()) << at << " s, " << shift << " rad";
      const auto [fastest, steps_past] = fastestOver(arm, 20.0 - at, alive);
      std::printf("[ measured ] plan switch at %.0f s, %+.2f rad: fastest %.5f × the limit\n", at, shift, fastest);
      EXPECT_LE(fastest, 1.0) << at << " s, " << shift << " rad";
      EXPECT_EQ(arm.status().mode, ArmMode::kTracking);
    }
  }
}

}  // namespace
}  // namespace phri

namespace phri {
namespace {

TEST(SimulatedArmEstop, StopsAMovingArmAndHoldsIt) {
  const Task task = loadTask(test::defaultTask());
  SimulatedArmConfig config;
  config.initial_q = task.start;
  SimulatedArm arm(*task.robot, config, 0);
  ASSERT_FALSE(arm.offerPlan(TimedPlan{1, 0, task.straightLine()}).has_value());
  for (int i = 0; i < 2000; ++i) arm.step();
  arm.setEstop(true, "test");
  for (int i = 0; i < 300; ++i) arm.step();  // settles
  const Eigen::VectorXd stopped = arm.physics().q();
  for (int i = 0; i < 3000; ++i) arm.step();
  EXPECT_EQ(arm.status().mode, ArmMode::kEstop);
  EXPECT_LT((arm.physics().q() - stopped).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_GT((stopped - task.start).cwiseAbs().maxCoeff(), 0.05);  // it had been moving
}

}  // namespace
}  // namespace phri

