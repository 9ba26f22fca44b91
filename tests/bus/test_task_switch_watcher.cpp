// What `phri task` takes from the bus as the task's answer (common/messages/task_switch).
#include <gtest/gtest.h>

#include <phri/messages/task_switch.hpp>

namespace phri {
namespace {

TaskSwitch taskTo(const Eigen::VectorXd& goal, int64_t utime) {
  TaskSwitch task;
  task.utime = utime;
  task.task_id = utime;
  task.goal_joints = goal;
  return task;
}

TEST(TaskSwitchWatcher, TheTasksPlanIsTheFirstNewPlanToItsGoalAfterTheSwitch) {
  const Eigen::VectorXd goal = Eigen::VectorXd::LinSpaced(7, 0.1, 0.7);
  const Eigen::VectorXd old_goal = Eigen::VectorXd::Constant(7, 1.0);
  TaskSwitchWatcher watcher;
  watcher.onPlan(1'000'000, 5, goal);  // nothing sent yet
  watcher.onStatus(2'000'000, 5);
  ASSERT_EQ(watcher.armUtime(), 2'000'000);
  watcher.sent(taskTo(goal, 2'000'000));
  EXPECT_FALSE(watcher.planId());
  // The planner's copy of the plan the arm tracked at the switch, even one that ends at the
  // new goal (the arm was already going there), sent after the switch.
  watcher.onPlan(2'500'000, 5, goal);
  EXPECT_FALSE(watcher.planId());
  watcher.onPlan(1'900'000, 6, goal);  // made before the switch
  watcher.onPlan(2'600'000, 6, old_goal);  // to another goal
  watcher.onPlan(2'600'000, 6, Eigen::VectorXd(goal + Eigen::VectorXd::Constant(7, 2e-3)));
  watcher.onPlan(2'600'000, 6, Eigen::VectorXd::LinSpaced(6, 0.1, 0.6));  // another arm
  EXPECT_FALSE(watcher.planId());
  watcher.onPlan(2'700'000, 7, Eigen::VectorXd(goal + Eigen::VectorXd::Constant(7, 5e-4)));
  EXPECT_EQ(watcher.planId(), 7);
  watcher.onPlan(2'800'000, 8, goal);  // a later plan does not replace the task's first
  EXPECT_EQ(watcher.planId(), 7);
}

TEST(TaskSwitchWatcher, AServiceAcknowledgesOnlyTheTaskItsHeartbeatNames) {
  TaskSwitchWatcher watcher;
  const std::vector<std::string> expected{"phri-planner", "phri-beta-estimator", "phri-theta-learner"};
  watcher.onHeartbeat("phri-planner", taskAcknowledgement(3'000'000));  // before any task was sent
  watcher.onStatus(3'000'000, 1);
  watcher.sent(taskTo(Eigen::VectorXd::Zero(7), 3'000'000));
  EXPECT_EQ(watcher.missing(expected), expected);
  watcher.onHeartbeat("phri-planner", "planning; " + taskAcknowledgement(3'000'000));
  watcher.onHeartbeat("phri-planner", "planning; " + taskAcknowledgement(3'000'000));
  watcher.onHeartbeat("phri-beta-estimator", "12 estimates; " + taskAcknowledgement(2'000'000));  // the task before
  watcher.onHeartbeat("phri-theta-learner", "θ̂ seq 4");
  EXPECT_EQ(watcher.missing(expected), (std::vector<std::string>{"phri-beta-estimator", "phri-theta-learner"}));
  watcher.onHeartbeat("phri-beta-estimator", taskAcknowledgement(3'000'000));
  watcher.onHeartbeat("phri-theta-learner", taskAcknowledgement(3'000'000));
  EXPECT_TRUE(watcher.missing(expected).empty());
}

}  // namespace
}  // namespace phri
