#pragma once
/// @file
/// TASK (lcmtypes/task_t.lcm) ↔ TaskSwitch.

#include <string>

#include <phri/messages/task_switch.hpp>
#include <phri/task_t.hpp>

namespace phri::lcmio {

phri::task_t toLcm(const TaskSwitch& task);
/// A task for an arm with `dof` joints. Throws InputError naming the channel and the task id
/// when the message is inconsistent (sizes, goal type) or unusable (taskSwitchProblem).
TaskSwitch fromLcm(const phri::task_t& msg, int dof, const std::string& channel);

}  // namespace phri::lcmio
