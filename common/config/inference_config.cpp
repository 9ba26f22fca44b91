#include <phri/config/inference_config.hpp>

#include <phri/formats/config_reader.hpp>
#include <phri/util/data_paths.hpp>

namespace phri {

InferenceConfig loadInferenceConfig(const std::string& path, const std::vector<std::string>& overrides) {
  const ConfigDocument doc = ConfigDocument::load(path, overrides);
  InferenceConfig config;
  readConfig(doc, config);
  config.relevance = RelevanceModel::load(config.relevance_model_path);
  return config;
}

std::string defaultInferenceConfigPath() { return dataPath("config/inference.yaml"); }

}  // namespace phri
