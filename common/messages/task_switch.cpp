#include <phri/messages/task_switch.hpp>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include <phri/util/error.hpp>

namespace phri {

std::optional<std::string> taskSwitchProblem(const TaskSwitch& task, int dof) {
  if (task.goal_joints.has_value() == task.goal_position.has_value()) return "needs exactly one goal (joints or position)";
  if (task.goal_joints && task.goal_joints->size() != dof) {
    return "goal has " + std::to_string(task.goal_joints->size()) + " joints, the arm " + std::to_string(dof);
  }
  if (task.goal_joints && !task.goal_joints->allFinite()) return "goal joints are not finite";
  if (task.goal_position && !task.goal_position->allFinite()) return "goal position is not finite";
  if (!(std::isfinite(task.duration) && task.duration > 0.0)) return "duration must be a positive number of seconds";
  if (!(std::isfinite(task.waypoint_spacing) && task.waypoint_spacing > 0.0 && task.waypoint_spacing <= task.duration)) {
    return "waypoint spacing must be positive and at most the duration";
  }
  if (task.initial_theta.size() != static_cast<Eigen::Index>(task.known.size())) {
    return std::to_string(task.known.size()) + " known features but " + std::to_string(task.initial_theta.size()) +
           " initial weights";
  }
  if (!task.initial_theta.allFinite()) return "initial weights are not finite";
  std::set<std::string> seen;
  for (const std::string& name : task.known) {
    if (name.empty()) return "a known feature has no name";
    if (!seen.insert(name).second) return "feature '" + name + "' is named twice";
  }
  if (task.task_id < 0) return "task id must not be negative";
  return std::nullopt;
}

nlohmann::json toJson(const TaskSwitch& task) {
  nlohmann::json json = {{"utime", task.utime},
                         {"task_id", task.task_id},
                         {"name", task.name},
                         {"duration", task.duration},
                         {"waypoint_spacing", task.waypoint_spacing},
                         {"known", task.known},
                         {"initial_theta", std::vector<double>(task.initial_theta.data(),
                                                               task.initial_theta.data() + task.initial_theta.size())}};
  if (task.goal_joints) json["goal_joints"] = std::vector<double>(task.goal_joints->data(), task.goal_joints->data() + task.goal_joints->size());
  if (task.goal_position) json["goal_position"] = std::vector<double>(task.goal_position->data(), task.goal_position->data() + 3);
  return json;
}

TaskSwitch taskSwitchFromJson(const nlohmann::json& json, int dof, const std::string& where) {
  TaskSwitch task;
  try {
    task.utime = json.at("utime").get<int64_t>();
    task.task_id = json.at("task_id").get<int64_t>();
    task.name = json.at("name").get<std::string>();
    task.duration = json.at("duration").get<double>();
    task.waypoint_spacing = json.at("waypoint_spacing").get<double>();
    task.known = json.at("known").get<std::vector<std::string>>();
    const auto theta = json.at("initial_theta").get<std::vector<double>>();
    task.initial_theta = Eigen::Map<const Eigen::VectorXd>(theta.data(), static_cast<Eigen::Index>(theta.size()));
    if (json.contains("goal_joints")) {
      const auto goal = json.at("goal_joints").get<std::vector<double>>();
      task.goal_joints = Eigen::Map<const Eigen::VectorXd>(goal.data(), static_cast<Eigen::Index>(goal.size()));
    }
    if (json.contains("goal_position")) {
      const auto goal = json.at("goal_position").get<std::vector<double>>();
      if (goal.size() != 3) throw InputError(where, "goal_position needs 3 numbers");
      task.goal_position = Eigen::Vector3d(goal[0], goal[1], goal[2]);
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where, std::string("malformed task (") + e.what() + ")");
  }
  if (auto problem = taskSwitchProblem(task, dof)) throw InputError(where, "task " + *problem);
  return task;
}

void TaskSwitchWatcher::onStatus(int64_t utime, int64_t plan_id) {
  arm_utime_ = utime;
  arm_plan_id_ = plan_id;
}

void TaskSwitchWatcher::sent(const TaskSwitch& task) {
  task_ = task;
  plan_before_ = arm_plan_id_;
  plan_id_.reset();
  acknowledged_.clear();
}

void TaskSwitchWatcher::onPlan(int64_t utime, int64_t plan_id, const Eigen::VectorXd& last_waypoint) {
  if (!task_ || plan_id_ || utime < task_->utime || plan_id <= plan_before_) return;
  if (task_->goal_joints) {
    if (last_waypoint.size() != task_->goal_joints->size()) return;
    if ((last_waypoint - *task_->goal_joints).cwiseAbs().maxCoeff() > 1e-3) return;
  }
  plan_id_ = plan_id;
}

void TaskSwitchWatcher::onHeartbeat(const std::string& name, const std::string& detail) {
  if (task_ && acknowledgedTask(detail) == task_->task_id) acknowledged_.insert(name);
}

std::vector<std::string> TaskSwitchWatcher::missing(const std::vector<std::string>& expected) const {
  std::vector<std::string> out;
  for (const std::string& name : expected) {
    if (!acknowledged_.count(name)) out.push_back(name);
  }
  return out;
}

std::string taskAcknowledgement(int64_t task_id) { return "task " + std::to_string(task_id); }

std::optional<int64_t> acknowledgedTask(const std::string& detail) {
  const size_t at = detail.rfind("task ");
  if (at == std::string::npos || at + 5 >= detail.size()) return std::nullopt;
  const std::string digits = detail.substr(at + 5);
  if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 18) return std::nullopt;
  return std::stoll(digits);
}

}  // namespace phri
