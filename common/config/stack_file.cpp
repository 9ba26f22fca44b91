#include <phri/config/stack_file.hpp>

#include <phri/formats/yaml_read.hpp>
#include <phri/util/error.hpp>

namespace phri {

Stack loadStack(const std::string& path) {
  const YamlContext root = loadYamlFile(path);
  Stack stack;
  stack.source = path;
  stack.lcm_url = readString(root, "lcm_url", "");
  if (root.has("restart")) {
    const YamlContext r = root.child("restart");
    stack.restart.initial_backoff = readDouble(r, "initial_backoff", stack.restart.initial_backoff);
    stack.restart.max_backoff = readDouble(r, "max_backoff", stack.restart.max_backoff);
    stack.restart.stable_after = readDouble(r, "stable_after", stack.restart.stable_after);
    stack.restart.max_restarts = readInt(r, "max_restarts", stack.restart.max_restarts);
    stack.restart.stop_grace = readDouble(r, "stop_grace", stack.restart.stop_grace);
    if (!(stack.restart.initial_backoff > 0) || stack.restart.max_backoff < stack.restart.initial_backoff ||
        stack.restart.max_restarts < 0 || !(stack.restart.stop_grace > 0)) {
      throw InputError(r.where, "backoffs and grace must be positive, max_backoff >= initial_backoff");
    }
  }
  if (!root.has("services") || !root.node["services"].IsSequence()) throw InputError(path, "expected a list 'services'");
  const YamlContext services = root.child("services");
  for (size_t i = 0; i < services.node.size(); ++i) {
    const YamlContext entry = services.child(i);
    StackService service;
    service.exec = readString(entry, "exec");
    if (service.exec.empty() || service.exec.find('/') != std::string::npos) {
      throw InputError(entry.where + ": exec", "must be an executable name, not a path");
    }
    service.config = resolvePath(readString(entry, "config"), path);
    service.host = readString(entry, "host", "");
    stack.services.push_back(service);
  }
  return stack;
}

}  // namespace phri
