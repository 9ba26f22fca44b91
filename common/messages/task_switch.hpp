#pragma once
/// @file
/// The TASK message (lcmtypes/task_t.lcm) as a plain value: a new goal, its timing and the
/// features to learn, for the services that were configured with a workcell (robot, scene,
/// feature definitions) to switch to. How each service switches: docs/services.md.

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace phri {

struct TaskSwitch {
  int64_t utime = 0;     ///< arm time of the latest ARM_STATUS the sender heard, µs
  int64_t task_id = -1;  ///< increasing; a copy of the current task is ignored
  std::string name;      ///< for logs
  std::optional<Eigen::VectorXd> goal_joints;    ///< rad; exactly one of the goals is set
  std::optional<Eigen::Vector3d> goal_position;  ///< m, world frame, feature frame origin
  double duration = 20.0;                        ///< s
  double waypoint_spacing = 0.5;                 ///< s
  /// The features learned in this task and their initial weights; empty: the configured ones.
  std::vector<std::string> known;
  Eigen::VectorXd initial_theta;
};

/// The one line that says what is wrong with `task` for an arm with `dof` joints (a goal of
/// another size, not exactly one goal, non-finite numbers, a non-positive duration or spacing,
/// more waypoint spacing than duration, `known` and `initial_theta` of different lengths or a
/// feature named twice); nullopt when it is usable.
std::optional<std::string> taskSwitchProblem(const TaskSwitch& task, int dof);

/// How a service says on its HEARTBEAT which TASK it follows: "task N" at the end of its
/// detail. `phri task` waits for it from the planner, the β-estimator and the θ-learner and
/// sends the TASK again until each has it (one restarting when it was sent missed it).
std::string taskAcknowledgement(int64_t task_id);
/// The task id a HEARTBEAT detail ends with ("… task N"), nullopt when none.
std::optional<int64_t> acknowledgedTask(const std::string& detail);

/// What the bus says about a switch, as `phri task` waits for it: the arm's time and plan, the
/// planner's first plan to the new goal, and which services name the task on their HEARTBEAT.
class TaskSwitchWatcher {
 public:
  /// An ARM_STATUS: the arm's time and the plan it tracks.
  void onStatus(int64_t utime, int64_t plan_id);
  /// `task` was sent, with the arm tracking its latest plan: that plan is not the task's.
  void sent(const TaskSwitch& task);
  /// A TRAJECTORY. The first one sent after the switch, newer than the plan the arm tracked
  /// then (the planner sends its current plan again every second: a copy of the old plan is
  /// not the task's, however late it comes) and ending at the task's goal joints (1e-3 rad)
  /// is the task's plan.
  void onPlan(int64_t utime, int64_t plan_id, const Eigen::VectorXd& last_waypoint);
  /// A HEARTBEAT: `name` acknowledges the task when `detail` ends with its id.
  void onHeartbeat(const std::string& name, const std::string& detail);

  std::optional<int64_t> armUtime() const { return arm_utime_; }
  /// The task's plan, once it came.
  std::optional<int64_t> planId() const { return plan_id_; }
  /// Of `expected`, the services that have not acknowledged the task.
  std::vector<std::string> missing(const std::vector<std::string>& expected) const;

 private:
  std::optional<int64_t> arm_utime_;
  int64_t arm_plan_id_ = -1;
  int64_t plan_before_ = -1;
  std::optional<TaskSwitch> task_;
  std::optional<int64_t> plan_id_;
  std::set<std::string> acknowledged_;
};

/// For the services' state files (the switched task survives their restarts).
nlohmann::json toJson(const TaskSwitch& task);
/// Throws InputError naming `where` when `json` is not a usable task for `dof` joints.
TaskSwitch taskSwitchFromJson(const nlohmann::json& json, int dof, const std::string& where);

}  // namespace phri
