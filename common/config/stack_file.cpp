#include <phri/config/stack_file.hpp>

#include <phri/formats/config_reader.hpp>

namespace phri {

Stack loadStack(const std::string& path, const std::vector<std::string>& overrides) {
  const ConfigDocument doc = ConfigDocument::load(path, overrides);
  Stack stack;
  stack.source = path;
  readConfig(doc, stack);
  return stack;
}

}  // namespace phri
