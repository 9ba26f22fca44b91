#include <phri/config/inference_config.hpp>

#include <phri/formats/yaml_read.hpp>
#include <phri/util/data_paths.hpp>
#include <phri/util/error.hpp>

namespace phri {

InferenceConfig loadInferenceConfig(const std::string& path) {
  const YamlContext root = loadYamlFile(path);
  InferenceConfig config;
  const YamlContext beta = root.child("beta");
  if (!root.has("beta")) throw InputError(path, "missing key 'beta'");
  config.estimator.variant = parseBetaVariant(readString(beta, "variant", "authors"), beta.where + ": variant");
  config.estimator.solver = readString(beta, "solver", "newton");
  makeCorrectionSolver(config.estimator.solver, beta.where + ": solver");
  config.estimator.tolerances.relative_constraint =
      readDouble(beta, "relative_constraint_tolerance", config.estimator.tolerances.relative_constraint);
  config.estimator.tolerances.stationarity = readDouble(beta, "stationarity_tolerance", config.estimator.tolerances.stationarity);
  config.estimator.tolerances.max_iterations = readInt(beta, "max_iterations", config.estimator.tolerances.max_iterations);

  config.relevance_model_path = resolvePath(readString(root, "relevance_model"), path);
  config.relevance = RelevanceModel::load(config.relevance_model_path);

  // Optional: which P(r = 1) drives θ̂ and the sequential filter's parameters (RelevanceFilter).
  if (root.has("relevance")) {
    const YamlContext relevance = root.child("relevance");
    if (!relevance.node.IsMap()) throw InputError(relevance.where, "expected a mapping (mode, prior, switch_probability)");
    RelevanceFilterOptions& r = config.learner.relevance;
    r.mode = parseRelevanceMode(readString(relevance, "mode", toString(r.mode)), relevance.where + ": mode");
    r.prior = readDouble(relevance, "prior", r.prior);
    r.switch_probability = readDouble(relevance, "switch_probability", r.switch_probability);
    r.validate(relevance.where);
  }

  if (!root.has("learning")) throw InputError(path, "missing key 'learning'");
  const YamlContext learning = root.child("learning");
  config.learner.method = parseLearningMethod(readString(learning, "method", "adaptive"), learning.where + ": method");
  const YamlContext gains = learning.child("gains");
  if (!learning.has("gains") || !gains.node.IsMap()) throw InputError(learning.where, "expected a mapping 'gains'");
  for (const auto& entry : gains.node) {
    const std::string name = entry.first.as<std::string>();
    const YamlContext g = gains.child(name);
    LearningGains value;
    value.alpha = readDouble(g, "alpha");
    value.cap = readDouble(g, "cap");
    value.lambda = readDouble(g, "lambda");
    if (!(value.alpha > 0.0) || !(value.cap > 0.0) || !(value.lambda > 0.0)) {
      throw InputError(g.where, "alpha, cap and lambda must be positive");
    }
    config.learner.gains[name] = value;
  }
  return config;
}

std::string defaultInferenceConfigPath() { return dataPath("config/inference.yaml"); }

}  // namespace phri
