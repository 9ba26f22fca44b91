#pragma once
/// @file
/// Config file of the planner service (deploy/config/planner.yaml). Errors name the file and key.

#include <map>
#include <string>
#include <vector>

#include <phri/config/sim_config.hpp>
#include <phri/planning/planner_node.hpp>
#include <phri/task/task_file.hpp>

namespace phri {

struct PlannerServiceConfig {
  std::string source;
  Task task;                                    ///< `task:`; its `planner:` section gives node.planner
  std::map<std::string, double> initial_theta;  ///< `{feature: weight}` before any THETA (others 0): node.theta
  PlannerNodeOptions node;
  /// `auth_key_file:` when set, every TRAJECTORY is signed with this key (a command_auth_t tag
  /// on TRAJECTORY_AUTH first; bus/command_auth.hpp, docs/security.md), and a TASK is obeyed
  /// only with a valid, fresh, new tag under it.
  std::string auth_key_file;
  double auth_max_age = 2.0;  ///< s a signed TASK's utime may differ from the arm's clock
  Channels channels;

  template <class V>
  void visit(V& v) {
    v.file("task", task, loadTask, schema::required());
    v("initial_theta", initial_theta);
    node.visit(v);
    v.path("auth_key_file", auth_key_file);
    v("auth_max_age", auth_max_age, schema::positive());
    v("channel_prefix", channels.prefix);
  }
};

/// `overrides`: "key=value" merged into the file first (ConfigDocument).
PlannerServiceConfig loadPlannerServiceConfig(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace phri
