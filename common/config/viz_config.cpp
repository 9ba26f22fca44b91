#include <phri/config/viz_config.hpp>

#include <phri/formats/config_reader.hpp>
#include <phri/formats/yaml_read.hpp>

namespace phri {

VizServiceConfig loadVizConfig(const std::string& path, const std::vector<std::string>& overrides) {
  const ConfigDocument doc = ConfigDocument::load(path, overrides);
  VizServiceConfig out;
  out.source = path;
  readConfig(doc, out);
  try {
    viz::checkBindAddress(out.server.bind_address, "bind_address");
  } catch (const InputError& e) {
    throw doc.error("bind_address", e.problem());
  }
  // The page loads the URDF itself; Task keeps the model, not its file, so read the key again
  // (loadTask has already checked it).
  out.robot_urdf = resolvePath(readString(loadYamlFile(out.task.source), "robot"), out.task.source);
  return out;
}

}  // namespace phri
