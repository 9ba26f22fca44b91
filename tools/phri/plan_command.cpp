// phri plan: a collision-free trajectory minimising θ̂ᵀΦ(ξ) for a task.
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>

#include <phri/config/planner_options_file.hpp>
#include <phri/formats/trajectory_file.hpp>
#include <phri/planning/planner.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/error.hpp>
#include "commands.hpp"

namespace phri::cli {

nlohmann::json planReportJson(const PlanResult& result, const Task& task, const PlannerOptions& options) {
  nlohmann::json features = nlohmann::json::object();
  if (result.features.size() == static_cast<int>(task.features.size())) {
    for (size_t i = 0; i < task.features.size(); ++i) features[task.features[i]->name()] = result.features[i];
  }
  return {{"status", statusName(result.status)},
          {"usable", result.usable},
          {"message", result.message},
          {"mode", modeName(options.mode)},
          {"iterations", result.iterations},
          {"subproblems", result.subproblems},
          {"ipopt_iterations", result.ipopt_iterations},
          {"inits_tried", result.inits_tried},
          {"time_ms", result.time_ms},
          {"cost", result.cost},
          {"max_violation", result.max_violation},
          {"min_clearance", result.min_clearance},
          {"scene_clearance", result.check.scene_clearance},
          {"self_clearance", result.check.self_clearance},
          {"postcheck", result.check.passed ? "passed" : result.check.problem},
          {"postcheck_configurations", result.check.configurations},
          {"waypoints", result.trajectory.numWaypoints()},
          {"features", features}};
}

void addPlanCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("plan", "plan a collision-free trajectory for a task (TrajOpt-style SQP on Ipopt)");
  auto task_path = std::make_shared<std::string>();
  auto theta_text = std::make_shared<std::string>();
  auto init_path = std::make_shared<std::string>();
  auto out_path = std::make_shared<std::string>();
  auto mode_text = std::make_shared<std::string>();
  cmd->add_option("--task", *task_path, "task YAML (its optional planner: section sets the options)")->required();
  cmd->add_option("--theta", *theta_text, "one weight per task feature, in the task's order (default: efficiency 1, others 0)");
  cmd->add_option("--init", *init_path, "seed trajectory JSON (warm start)");
  cmd->add_option("--out", *out_path, "write the trajectory JSON here");
  cmd->add_option("--mode", *mode_text, "sqp (TrajOpt SQP, default) or nlp (one Ipopt NLP)");
  cmd->footer("Prints a JSON report on stdout. Exit code 0 with a usable (post-checked) plan, 1 without one, "
              "2 on bad input.");
  cmd->callback([=] {
    const Task task = loadTask(*task_path);
    PlannerOptions options = loadPlannerOptions(*task_path);
    if (!mode_text->empty()) options.mode = parseMode(*mode_text, "--mode");
    Planner planner(task, options);
    PlanRequest request = planner.defaultRequest();
    if (!theta_text->empty()) {
      request.theta = parseNumberList(*theta_text, "--theta");
      if (request.theta.size() != static_cast<int>(task.features.size())) {
        std::string names;
        for (const auto& f : task.features) names += (names.empty() ? "" : ",") + f->name();
        throw InputError("--theta", "expected " + std::to_string(task.features.size()) + " weights (" + names + "), got " +
                                        std::to_string(request.theta.size()));
      }
    }
    if (!init_path->empty()) {
      const Trajectory init = readTrajectoryFile(*init_path);
      if (init.dof() != task.robot->dof()) {
        throw InputError(*init_path, "waypoints have " + std::to_string(init.dof()) + " joints; the task's robot has " +
                                         std::to_string(task.robot->dof()));
      }
      request.init = init.waypoints;
    }
    const PlanResult result = planner.plan(request);
    if (result.status == PlanStatus::kBadInput) throw InputError(*task_path, result.message);
    if (!out_path->empty() && result.usable) writeTrajectoryFile(result.trajectory, *out_path);
    std::cout << planReportJson(result, task, options).dump(2) << std::endl;
    if (!result.usable) std::exit(1);
  });
}

}  // namespace phri::cli
