#include <phri/config/planner_options_file.hpp>
#include <phri/config/planner_service_config.hpp>

#include <phri/formats/config_reader.hpp>

namespace phri {

PlannerServiceConfig loadPlannerServiceConfig(const std::string& path, const std::vector<std::string>& overrides) {
  const ConfigDocument doc = ConfigDocument::load(path, overrides);
  PlannerServiceConfig config;
  config.source = path;
  readConfig(doc, config);
  config.node.planner = loadPlannerOptions(config.task.source);
  config.node.theta = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(config.task.features.size()));
  for (const auto& [name, weight] : config.initial_theta) {
    const int f = config.task.findFeature(name);
    if (f < 0) throw doc.error("initial_theta." + name, "the task has no such feature");
    config.node.theta[f] = weight;
  }
  return config;
}

}  // namespace phri
