#include <phri/config/planner_options_file.hpp>
#include <phri/config/planner_service_config.hpp>

#include <phri/formats/yaml_read.hpp>
#include <phri/util/error.hpp>

namespace phri {

PlannerServiceConfig loadPlannerServiceConfig(const std::string& path) {
  const YamlContext root = loadYamlFile(path);
  const std::string task_path = resolvePath(readString(root, "task"), path);
  PlannerServiceConfig config;
  config.source = path;
  config.task = loadTask(task_path);
  config.options = loadPlannerOptions(task_path);
  config.start_delay = readDouble(root, "start_delay", config.start_delay);
  config.replan_lookahead = readDouble(root, "replan_lookahead", config.replan_lookahead);
  if (config.start_delay < 0.0 || config.replan_lookahead < 0.0) {
    throw InputError(path, "start_delay and replan_lookahead must be >= 0");
  }
  config.state_file = readString(root, "state_file", "");
  config.channels.prefix = readString(root, "channel_prefix", "");
  config.theta = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(config.task.features.size()));
  if (root.has("initial_theta")) {
    const YamlContext initial = root.child("initial_theta");
    for (size_t f = 0; f < config.task.features.size(); ++f) {
      config.theta[f] = readDouble(initial, config.task.features[f]->name(), 0.0);
    }
  }
  return config;
}

}  // namespace phri
