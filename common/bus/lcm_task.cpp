#include <phri/bus/lcm_task.hpp>

#include <fmt/format.h>

#include <phri/util/error.hpp>

namespace phri::lcmio {

phri::task_t toLcm(const TaskSwitch& task) {
  phri::task_t msg;
  msg.utime = task.utime;
  msg.task_id = task.task_id;
  msg.name = task.name;
  msg.goal_type = task.goal_joints ? phri::task_t::GOAL_JOINTS : phri::task_t::GOAL_POSITION;
  if (task.goal_joints) msg.goal_joints.assign(task.goal_joints->data(), task.goal_joints->data() + task.goal_joints->size());
  msg.num_joints = static_cast<int32_t>(msg.goal_joints.size());
  const Eigen::Vector3d position = task.goal_position.value_or(Eigen::Vector3d::Zero());
  for (int i = 0; i < 3; ++i) msg.goal_position[i] = position[i];
  msg.duration = task.duration;
  msg.waypoint_spacing = task.waypoint_spacing;
  msg.num_known = static_cast<int32_t>(task.known.size());
  msg.known = task.known;
  msg.initial_theta.assign(task.initial_theta.data(), task.initial_theta.data() + task.initial_theta.size());
  return msg;
}

TaskSwitch fromLcm(const phri::task_t& msg, int dof, const std::string& channel) {
  const std::string where = fmt::format("{} task {}", channel, msg.task_id);
  if (static_cast<int>(msg.goal_joints.size()) != msg.num_joints || static_cast<int>(msg.known.size()) != msg.num_known ||
      static_cast<int>(msg.initial_theta.size()) != msg.num_known) {
    throw InputError(where, "array sizes disagree with num_joints/num_known");
  }
  TaskSwitch task;
  task.utime = msg.utime;
  task.task_id = msg.task_id;
  task.name = msg.name;
  if (msg.goal_type == phri::task_t::GOAL_JOINTS) {
    task.goal_joints = Eigen::Map<const Eigen::VectorXd>(msg.goal_joints.data(), msg.num_joints);
  } else if (msg.goal_type == phri::task_t::GOAL_POSITION) {
    if (msg.num_joints != 0) throw InputError(where, "a position goal with joint values");
    task.goal_position = Eigen::Vector3d(msg.goal_position[0], msg.goal_position[1], msg.goal_position[2]);
  } else {
    throw InputError(where, fmt::format("unknown goal_type {}", static_cast<int>(msg.goal_type)));
  }
  task.duration = msg.duration;
  task.waypoint_spacing = msg.waypoint_spacing;
  task.known = msg.known;
  task.initial_theta = Eigen::Map<const Eigen::VectorXd>(msg.initial_theta.data(), msg.num_known);
  if (auto problem = taskSwitchProblem(task, dof)) throw InputError(where, *problem);
  return task;
}

}  // namespace phri::lcmio
