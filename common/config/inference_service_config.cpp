#include <phri/config/inference_service_config.hpp>

#include <phri/formats/yaml_read.hpp>
#include <phri/util/error.hpp>

namespace phri {
namespace {

std::vector<std::string> readNames(const YamlContext& root, const std::string& key) {
  if (!root.has(key) || !root.node[key].IsSequence() || root.node[key].size() == 0) {
    throw InputError(root.where, "expected a non-empty list '" + key + "' of feature names");
  }
  std::vector<std::string> names;
  for (size_t i = 0; i < root.node[key].size(); ++i) {
    try {
      names.push_back(root.node[key][i].as<std::string>());
    } catch (const YAML::Exception&) {
      throw InputError(root.where + ": " + key + "[" + std::to_string(i) + "]", "expected a feature name");
    }
  }
  return names;
}

}  // namespace

BetaEstimatorServiceConfig loadBetaEstimatorServiceConfig(const std::string& path) {
  const YamlContext root = loadYamlFile(path);
  BetaEstimatorServiceConfig config;
  config.source = path;
  config.task = loadTask(resolvePath(readString(root, "task"), path));
  config.inference = loadInferenceConfig(resolvePath(readString(root, "inference"), path));
  // The deformation's sign follows the driver's torque sign (docs/driver-contract.md): the
  // simulator's + pushes toward +q, Kinova's recorded data the other way.
  config.task.deformation_mu = readDouble(root, "deformation_mu", config.task.deformation_mu);
  if (config.task.deformation_mu == 0.0) throw InputError(path + ": deformation_mu", "must be non-zero");
  config.known = readNames(root, "known");
  config.task.featureSet().subset(config.known);  // every known feature must be the task's
  config.remembered_plans = readInt(root, "remembered_plans", config.remembered_plans);
  if (config.remembered_plans < 1) throw InputError(path + ": remembered_plans", "must be at least 1");
  config.channels.prefix = readString(root, "channel_prefix", "");
  return config;
}

ThetaLearnerServiceConfig loadThetaLearnerServiceConfig(const std::string& path) {
  const YamlContext root = loadYamlFile(path);
  ThetaLearnerServiceConfig config;
  config.source = path;
  config.inference = loadInferenceConfig(resolvePath(readString(root, "inference"), path));
  if (root.has("method")) config.inference.learner.method = parseLearningMethod(readString(root, "method"), path + ": method");
  if (root.has("relevance_mode")) {
    config.inference.learner.relevance.mode = parseRelevanceMode(readString(root, "relevance_mode"), path + ": relevance_mode");
  }
  config.known = readNames(root, "known");
  config.initial_theta = root.has("initial_theta") ? readVector(root, "initial_theta", static_cast<int>(config.known.size()))
                                                   : Eigen::VectorXd::Zero(static_cast<Eigen::Index>(config.known.size()));
  config.state_file = readString(root, "state_file", "");
  config.republish_period = readDouble(root, "republish_period", config.republish_period);
  if (!(config.republish_period > 0.0)) throw InputError(path + ": republish_period", "must be positive");
  config.channels.prefix = readString(root, "channel_prefix", "");
  return config;
}

}  // namespace phri
