#include <phri/config/bridge_config.hpp>

#include <regex>
#include <utility>

#include <phri/formats/config_reader.hpp>

namespace phri {

BridgeServiceConfig loadBridgeServiceConfig(const std::string& path, const std::vector<std::string>& overrides) {
  const ConfigDocument doc = ConfigDocument::load(path, overrides);
  BridgeServiceConfig config;
  config.source = path;
  readConfig(doc, config);
  for (const auto& [name, direction] : {std::pair<std::string, const BridgeDirection*>{"to_remote", &config.to_remote},
                                        {"to_local", &config.to_local}}) {
    for (const auto& [key, patterns] : {std::pair<std::string, const std::vector<std::string>*>{"channels", &direction->channels},
                                        {"faults_on", &direction->faults_on},
                                        {"log_lost", &direction->log_lost}}) {
      for (const std::string& pattern : *patterns) {
        try {
          std::regex check(pattern);
        } catch (const std::regex_error& e) {
          throw doc.error(name + "." + key, "'" + pattern + "' is not a regular expression (" + e.what() + ")");
        }
      }
    }
  }
  return config;
}

}  // namespace phri
