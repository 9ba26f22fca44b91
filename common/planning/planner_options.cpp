#include <phri/planning/planner_options.hpp>

#include <phri/util/error.hpp>

namespace phri {

std::string modeName(PlannerMode mode) { return mode == PlannerMode::kSqp ? "sqp" : "nlp"; }

PlannerMode parseMode(const std::string& text, const std::string& input) {
  if (text == "sqp") return PlannerMode::kSqp;
  if (text == "nlp") return PlannerMode::kNlp;
  throw InputError(input, "unknown planner mode '" + text + "' (sqp, nlp)");
}

}  // namespace phri
