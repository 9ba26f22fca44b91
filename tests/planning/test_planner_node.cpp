// The planner service's logic: first plan after the bias delay, warm replans on θ̂ changes that
// keep the tracked plan's head and its goal time and respect the velocity limits.
#include <gtest/gtest.h>

#include <phri/config/planner_options_file.hpp>
#include <phri/planning/planner_node.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

ArmStatus statusAt(int64_t utime, const Eigen::VectorXd& q) {
  ArmStatus s;
  s.utime = utime;
  s.q = q;
  s.dq = Eigen::VectorXd::Zero(q.size());
  return s;
}

void expectWithinVelocityLimits(const Trajectory& t, const RobotModel& robot) {
  for (int k = 1; k < t.numWaypoints(); ++k) {
    const double dt = t.times[k] - t.times[k - 1];
    ASSERT_GT(dt, 1e-3) << "a (near) zero-length segment at waypoint " << k;
    for (int j = 0; j < t.dof(); ++j) {
      const double v = std::abs(t.waypoints(k, j) - t.waypoints(k - 1, j)) / dt;
      EXPECT_LE(v, robot.movableJoint(j).limits.velocity * (1 + 1e-6)) << "segment " << k << " joint " << j;
    }
  }
}

TEST(PlannerNode, PlansAfterTheDelayAndReplansWarmOnThetaChanges) {
  const Task task = loadTask(test::defaultTask());
  PlannerNodeOptions options;
  options.planner = loadPlannerOptions(test::defaultTask());
  options.theta = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(task.features.size()));
  options.theta[0] = 1.0;  // efficiency
  options.start_delay = 1.0;
  options.replan_lookahead = 1.0;
  PlannerNode node(task, options);
  const int64_t t0 = 10'000'000;
  EXPECT_FALSE(node.onStatus(statusAt(t0, task.start)).plan);
  EXPECT_FALSE(node.onStatus(statusAt(t0 + 500'000, task.start)).plan);  // still measuring bias
  const auto first = node.onStatus(statusAt(t0 + 1'000'000, task.start));
  ASSERT_TRUE(first.plan) << (first.dropped ? *first.dropped : "");
  EXPECT_EQ(first.plan->start_utime, t0 + 1'000'000);
  EXPECT_DOUBLE_EQ(first.plan->trajectory.duration(), task.duration);
  EXPECT_TRUE(node.onStatus(statusAt(t0, task.start)).dropped);  // stale status

  // 3.3 s into the plan, θ_table rises: keep the plan's next second, then the new optimum.
  const int64_t now = first.plan->start_utime + 3'300'000;
  const Eigen::VectorXd q_now = first.plan->trajectory.positionAt(3.3);
  EXPECT_FALSE(node.onStatus(statusAt(now, q_now)).plan);
  ThetaState learned;
  learned.seq = 1;
  learned.features = {"table"};
  learned.theta = Eigen::VectorXd::Constant(1, 1.0);
  const auto replan = node.onTheta(learned);
  ASSERT_TRUE(replan.plan) << (replan.dropped ? *replan.dropped : "");
  const Trajectory& joined = replan.plan->trajectory;
  EXPECT_GT(replan.plan->plan_id, first.plan->plan_id);
  EXPECT_EQ(replan.plan->start_utime, now);
  EXPECT_LT((joined.positionAt(0.0) - q_now).norm(), 1e-12);                       // starts where the arm is driven
  EXPECT_LT((joined.positionAt(1.0) - first.plan->trajectory.positionAt(4.3)).norm(), 1e-9);  // head kept
  EXPECT_NEAR(joined.times[joined.numWaypoints() - 1], task.duration - 3.3, 1e-9);  // same goal time
  EXPECT_LT((joined.waypoints.bottomRows(1).transpose() - *task.goal_joints).norm(), 1e-6);
  {
    SCOPED_TRACE("first replan");
    expectWithinVelocityLimits(joined, *task.robot);
  }
  EXPECT_FALSE(node.onTheta(learned).plan);  // a republish of the same θ̂

  // A second change plans from the joined plan: still the same goal time, still within limits.
  const int64_t later = now + 2'700'000;
  node.onStatus(statusAt(later, joined.positionAt(2.7)));
  learned.seq = 2;
  learned.theta[0] = 0.5;
  const auto again = node.onTheta(learned);
  ASSERT_TRUE(again.plan) << (again.dropped ? *again.dropped : "");
  EXPECT_NEAR(again.plan->trajectory.times[again.plan->trajectory.numWaypoints() - 1], task.duration - 6.0, 1e-9);
  {
    SCOPED_TRACE("second replan");
    expectWithinVelocityLimits(again.plan->trajectory, *task.robot);
  }

  learned.seq = 3;
  learned.features = {"elbow"};
  EXPECT_TRUE(node.onTheta(learned).dropped);
}

}  // namespace
}  // namespace phri
