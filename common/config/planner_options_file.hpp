#pragma once
/// @file
/// The `planner:` section of a task file, read into PlannerOptions.

#include <string>

#include <phri/planning/planner_options.hpp>

namespace phri {

/// Reads a task file's optional `planner:` section over the defaults. Throws InputError.
PlannerOptions loadPlannerOptions(const std::string& task_path);

}  // namespace phri
