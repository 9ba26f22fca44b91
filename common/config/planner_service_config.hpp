#pragma once
/// @file
/// Config file of the planner service (deploy/config/planner.yaml). Errors name the file and key.

#include <string>

#include <phri/config/sim_config.hpp>
#include <phri/planning/planner_options.hpp>
#include <phri/task/task_file.hpp>

namespace phri {

struct PlannerServiceConfig {
  std::string source;
  Task task;                      ///< `task:`; its `planner:` section gives `options`
  PlannerOptions options;
  Eigen::VectorXd theta;          ///< `initial_theta: {feature: weight}`, one per task feature (others 0)
  double start_delay = 1.0;       ///< s of arm time before the first plan (see PlannerNode)
  double replan_lookahead = 1.0;  ///< s of the tracked plan a replan keeps
  std::string state_file;         ///< last plan and its θ̂ (relative to the working directory)
  Channels channels;
};

PlannerServiceConfig loadPlannerServiceConfig(const std::string& path);

}  // namespace phri
