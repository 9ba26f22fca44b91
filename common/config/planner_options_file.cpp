#include <phri/config/planner_options_file.hpp>

#include <phri/formats/config_reader.hpp>

namespace phri {

PlannerOptions loadPlannerOptions(const std::string& task_path) {
  PlannerOptions options;
  const ConfigDocument doc = ConfigDocument::load(task_path);
  // Only this section is the planner's: the task loader reads the rest of the file.
  ConfigReader(doc, doc.root(), "").section("planner", options);
  return options;
}

}  // namespace phri
