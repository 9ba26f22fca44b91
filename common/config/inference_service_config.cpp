#include <phri/config/inference_service_config.hpp>

#include <phri/formats/config_reader.hpp>

namespace phri {

BetaEstimatorServiceConfig loadBetaEstimatorServiceConfig(const std::string& path, const std::vector<std::string>& overrides) {
  const ConfigDocument doc = ConfigDocument::load(path, overrides);
  BetaEstimatorServiceConfig config;
  config.source = path;
  readConfig(doc, config);
  try {
    config.task.featureSet().subset(config.known);  // every known feature must be the task's
  } catch (const InputError& e) {
    throw doc.error("known", e.what());
  }
  return config;
}

ThetaLearnerServiceConfig loadThetaLearnerServiceConfig(const std::string& path, const std::vector<std::string>& overrides) {
  const ConfigDocument doc = ConfigDocument::load(path, overrides);
  ThetaLearnerServiceConfig config;
  config.source = path;
  readConfig(doc, config);
  if (config.initial_theta.size() == 0) config.initial_theta = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(config.known.size()));
  return config;
}

}  // namespace phri
