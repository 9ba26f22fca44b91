#pragma once
/// @file
/// Config file of the planner service (deploy/config/planner.yaml). Errors name the file and key.

#include <map>
#include <string>
#include <vector>

#include <phri/config/sim_config.hpp>
#include <phri/planning/planner_options.hpp>
#include <phri/task/task_file.hpp>

namespace phri {

struct PlannerServiceConfig {
  std::string source;
  Task task;                      ///< `task:`; its `planner:` section gives `options`
  PlannerOptions options;
  std::map<std::string, double> initial_theta;  ///< `{feature: weight}` before any THETA (others 0)
  Eigen::VectorXd theta;          ///< initial_theta, one per task feature
  double start_delay = 1.0;       ///< s of arm time before the first plan (see PlannerNode)
  double replan_lookahead = 1.0;  ///< s of the tracked plan a replan keeps
  std::string state_file;         ///< last plan and its θ̂ (relative to the working directory)
  Channels channels;

  template <class V>
  void visit(V& v) {
    v.file("task", task, loadTask, schema::required());
    v("initial_theta", initial_theta);
    v("start_delay", start_delay, schema::nonNegative());
    v("replan_lookahead", replan_lookahead, schema::nonNegative());
    v("state_file", state_file);
    v("channel_prefix", channels.prefix);
  }
};

/// `overrides`: "key=value" merged into the file first (ConfigDocument).
PlannerServiceConfig loadPlannerServiceConfig(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace phri
