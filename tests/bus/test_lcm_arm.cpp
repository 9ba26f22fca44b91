// The LCM conversions of arm status, plans, wrenches and interactions.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <limits>

#include <phri/bus/lcm_arm.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

using test::expectInputError;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ArmStatus sampleStatus() {
  ArmStatus s;
  s.utime = 123456;
  s.seq = 7;
  s.q = Eigen::VectorXd::LinSpaced(7, 1, 2);
  s.dq = Eigen::VectorXd::LinSpaced(7, -0.1, 0.1);
  s.tau_measured = Eigen::VectorXd::LinSpaced(7, 3, 4);
  s.tau_external = Eigen::VectorXd::LinSpaced(7, -1, 1);
  s.plan_id = 4;
  s.trajectory_time = 2.5;
  s.mode = ArmMode::kTracking;
  s.limited = kLimitedVelocity | kLimitedEffort;
  s.refused_plan_id = 3;
  s.reason = "plan 3: starts 0.2 rad from the arm";
  return s;
}

TEST(LcmArm, StatusRoundTripsThroughTheWireFormat) {
  const ArmStatus s = sampleStatus();
  const phri::arm_status_t msg = lcmio::toLcm(s, std::vector<std::string>(7, "j"));
  std::vector<uint8_t> buffer(msg.getEncodedSize());
  ASSERT_EQ(msg.encode(buffer.data(), 0, static_cast<int>(buffer.size())), static_cast<int>(buffer.size()));
  phri::arm_status_t decoded;
  ASSERT_GT(decoded.decode(buffer.data(), 0, static_cast<int>(buffer.size())), 0);
  const ArmStatus back = lcmio::fromLcm(decoded, 7, "ARM_STATUS");
  EXPECT_EQ(back.q, s.q);
  EXPECT_EQ(back.tau_external, s.tau_external);
  EXPECT_EQ(back.mode, s.mode);
  EXPECT_EQ(back.plan_id, 4);
  EXPECT_EQ(back.trajectory_time, 2.5);
  EXPECT_EQ(back.limited, kLimitedVelocity | kLimitedEffort);
  EXPECT_EQ(back.refused_plan_id, 3);
  EXPECT_EQ(back.reason, s.reason);
}

TEST(LcmArm, BadStatusMessagesAreRefusedWithOneLine) {
  phri::arm_status_t msg = lcmio::toLcm(sampleStatus(), {});
  expectInputError([&] { lcmio::fromLcm(msg, 6, "ARM_STATUS"); }, "ARM_STATUS", "num_joints");
  phri::arm_status_t nan = msg;
  nan.tau_external[3] = kNaN;
  expectInputError([&] { lcmio::fromLcm(nan, 7, "ARM_STATUS"); }, "ARM_STATUS", "tau_external is not finite");
  phri::arm_status_t short_q = msg;
  short_q.q.pop_back();
  expectInputError([&] { lcmio::fromLcm(short_q, 7, "ARM_STATUS"); }, "ARM_STATUS", "q has 6 values");
  phri::arm_status_t mode = msg;
  mode.mode = 9;
  expectInputError([&] { lcmio::fromLcm(mode, 7, "ARM_STATUS"); }, "ARM_STATUS", "mode");
  phri::arm_status_t limited = msg;
  limited.limited = 64;
  expectInputError([&] { lcmio::fromLcm(limited, 7, "ARM_STATUS"); }, "ARM_STATUS", "unknown limited bits 0x40");
}

TEST(LcmArm, TrajectoryRoundTripsAndBadOnesAreRefused) {
  const Task task = loadTask(test::defaultTask());
  const TimedPlan plan{9, 5'000'000, task.straightLine()};
  const phri::trajectory_t msg = lcmio::toLcm(plan, 1);
  const TimedPlan back = lcmio::fromLcm(msg, 7, "TRAJECTORY");
  EXPECT_EQ(back.plan_id, 9);
  EXPECT_EQ(back.start_utime, 5'000'000);
  EXPECT_EQ(back.trajectory.waypoints, plan.trajectory.waypoints);
  EXPECT_EQ(back.trajectory.joint_names, task.robot->movableJointNames());

  phri::trajectory_t nan = msg;
  nan.waypoints[10][2] = kNaN;
  expectInputError([&] { lcmio::fromLcm(nan, 7, "TRAJECTORY"); }, "TRAJECTORY plan 9", "finite");
  phri::trajectory_t times = msg;
  times.times[5] = times.times[4];
  expectInputError([&] { lcmio::fromLcm(times, 7, "TRAJECTORY"); }, "TRAJECTORY plan 9", "increas");
  phri::trajectory_t ragged = msg;
  ragged.waypoints[3].pop_back();
  expectInputError([&] { lcmio::fromLcm(ragged, 7, "TRAJECTORY"); }, "TRAJECTORY plan 9", "waypoint 3");
  phri::trajectory_t one = msg;
  one.num_waypoints = 1;
  expectInputError([&] { lcmio::fromLcm(one, 7, "TRAJECTORY"); }, "TRAJECTORY plan 9", "at least 2");
  expectInputError([&] { lcmio::fromLcm(msg, 6, "TRAJECTORY"); }, "TRAJECTORY plan 9", "num_joints");
}

TEST(LcmArm, BadWrenchesAreRefused) {
  TimedWrench w;
  w.link = "j2s7s300_end_effector";
  w.force = Eigen::Vector3d(1, 2, 3);
  w.duration = 0.05;
  phri::human_wrench_t msg = lcmio::toLcm(w);
  EXPECT_EQ(lcmio::fromLcm(msg, "HUMAN_WRENCH").force, w.force);
  phri::human_wrench_t nan = msg;
  nan.torque[1] = kNaN;
  expectInputError([&] { lcmio::fromLcm(nan, "HUMAN_WRENCH"); }, "HUMAN_WRENCH", "torque is not finite");
  phri::human_wrench_t forever = msg;
  forever.duration = 1e9;
  expectInputError([&] { lcmio::fromLcm(forever, "HUMAN_WRENCH"); }, "HUMAN_WRENCH", "duration");
  phri::human_wrench_t nowhere = msg;
  nowhere.link = "";
  expectInputError([&] { lcmio::fromLcm(nowhere, "HUMAN_WRENCH"); }, "HUMAN_WRENCH", "link");
}

// INTERACTION is validated here, once: the β-estimator's node takes its events as given.
TEST(LcmArm, BadInteractionsAreRefusedWithOneLine) {
  InteractionEvent e;
  e.utime = 5'000'000;
  e.seq = 1;
  e.plan_id = 3;
  e.trajectory_time = 1.0;
  e.u_h = Eigen::VectorXd::Constant(7, 2.0);
  e.q = Eigen::VectorXd::Zero(7);
  const phri::interaction_t msg = lcmio::toLcm(e);
  EXPECT_EQ(lcmio::fromLcm(msg, 7, "INTERACTION").u_h, e.u_h);
  phri::interaction_t nan = msg;
  nan.u_h[3] = std::nan("");
  expectInputError([&] { lcmio::fromLcm(nan, 7, "INTERACTION"); }, "INTERACTION", "u_h is not finite");
  phri::interaction_t no_time = msg;
  no_time.trajectory_time = std::nan("");
  expectInputError([&] { lcmio::fromLcm(no_time, 7, "INTERACTION"); }, "INTERACTION", "trajectory_time is not finite");
  expectInputError([&] { lcmio::fromLcm(msg, 6, "INTERACTION"); }, "INTERACTION", "num_joints is 7, expected 6");
}

// The services' conversions compose on LCM's in-process memq:// transport: a status published
// by the arm side arrives whole at a subscriber.
TEST(LcmArm, StatusTravelsOverMemq) {
  lcm::LCM bus("memq://");
  ASSERT_TRUE(bus.good());
  struct Sink {
    std::vector<ArmStatus> got;
    void on(const lcm::ReceiveBuffer*, const std::string& channel, const phri::arm_status_t* msg) {
      got.push_back(lcmio::fromLcm(*msg, 7, channel));
    }
  } sink;
  bus.subscribe("ARM_STATUS", &Sink::on, &sink);
  const phri::arm_status_t msg = lcmio::toLcm(sampleStatus(), std::vector<std::string>(7, "j"));
  bus.publish("ARM_STATUS", &msg);
  ASSERT_GT(bus.handleTimeout(100), 0);
  ASSERT_EQ(sink.got.size(), 1u);
  EXPECT_EQ(sink.got[0].tau_external, sampleStatus().tau_external);
}

}  // namespace
}  // namespace phri

#include <nlohmann/json.hpp>
#include <phri/bus/lcm_task.hpp>

namespace phri {
namespace {

phri::task_t sampleTask() {
  TaskSwitch task;
  task.utime = 42;
  task.task_id = 42;
  task.name = "back";
  task.goal_joints = Eigen::VectorXd::LinSpaced(7, 0.1, 0.7);
  task.duration = 12.0;
  task.waypoint_spacing = 0.5;
  task.known = {"table", "cup"};
  task.initial_theta = Eigen::Vector2d(0.5, -0.25);
  return lcmio::toLcm(task);
}

TEST(LcmTask, RoundTripsThroughTheWireFormat) {
  const phri::task_t msg = sampleTask();
  std::vector<uint8_t> buffer(msg.getEncodedSize());
  ASSERT_EQ(msg.encode(buffer.data(), 0, static_cast<int>(buffer.size())), static_cast<int>(buffer.size()));
  phri::task_t decoded;
  ASSERT_EQ(decoded.decode(buffer.data(), 0, static_cast<int>(buffer.size())), static_cast<int>(buffer.size()));
  const TaskSwitch task = lcmio::fromLcm(decoded, 7, "TASK");
  EXPECT_EQ(task.task_id, 42);
  ASSERT_TRUE(task.goal_joints);
  EXPECT_EQ(*task.goal_joints, Eigen::VectorXd::LinSpaced(7, 0.1, 0.7));
  EXPECT_FALSE(task.goal_position);
  EXPECT_EQ(task.known, (std::vector<std::string>{"table", "cup"}));
  EXPECT_EQ(task.initial_theta, Eigen::Vector2d(0.5, -0.25));
  EXPECT_EQ(toJson(taskSwitchFromJson(toJson(task), 7, "state")), toJson(task));
}

TEST(LcmTask, AHeartbeatDetailAcknowledgesTheTaskItEndsWith) {
  EXPECT_EQ(acknowledgedTask("planning; " + taskAcknowledgement(1766000000123456)), 1766000000123456);
  EXPECT_EQ(acknowledgedTask("θ̂ seq 4; " + taskAcknowledgement(0)), 0);
  for (const std::string detail : {"planning", "task finished", "task ", "task 12x", "task -3", "task 99999999999999999999"}) {
    EXPECT_FALSE(acknowledgedTask(detail)) << detail;
  }
}

TEST(LcmTask, BadTasksAreRefusedWithTheirReason) {
  const auto refused = [](phri::task_t msg, int dof, const std::string& expected) {
    SCOPED_TRACE(expected);
    expectInputError([&] { lcmio::fromLcm(msg, dof, "TASK"); }, "TASK task 42", expected);
  };
  refused(sampleTask(), 6, "goal has 7 joints, the arm 6");
  phri::task_t nan = sampleTask();
  nan.goal_joints[3] = kNaN;
  refused(nan, 7, "goal joints are not finite");
  phri::task_t sizes = sampleTask();
  sizes.num_known = 3;
  refused(sizes, 7, "array sizes disagree");
  phri::task_t type = sampleTask();
  type.goal_type = 9;
  refused(type, 7, "unknown goal_type 9");
  phri::task_t duration = sampleTask();
  duration.duration = 0.0;
  refused(duration, 7, "duration must be a positive");
  phri::task_t spacing = sampleTask();
  spacing.waypoint_spacing = 20.0;
  refused(spacing, 7, "waypoint spacing");
  phri::task_t twice = sampleTask();
  twice.known = {"table", "table"};
  refused(twice, 7, "named twice");
  phri::task_t position = sampleTask();
  position.goal_type = phri::task_t::GOAL_POSITION;
  refused(position, 7, "a position goal with joint values");
  position.num_joints = 0;
  position.goal_joints.clear();
  EXPECT_TRUE(lcmio::fromLcm(position, 7, "TASK").goal_position);
}

}  // namespace
}  // namespace phri
