#include <phri/messages/theta.hpp>

#include <phri/util/error.hpp>

namespace phri {

LearningMethod parseLearningMethod(const std::string& text, const std::string& where) {
  if (text == "fixed") return LearningMethod::kFixed;
  if (text == "adaptive") return LearningMethod::kAdaptive;
  throw InputError(where, "unknown learning method '" + text + "' (fixed, adaptive)");
}

const char* toString(LearningMethod method) { return method == LearningMethod::kFixed ? "fixed" : "adaptive"; }

RelevanceMode parseRelevanceMode(const std::string& text, const std::string& where) {
  if (text == "per_push") return RelevanceMode::kPerPush;
  if (text == "sequential") return RelevanceMode::kSequential;
  throw InputError(where, "unknown relevance mode '" + text + "' (per_push, sequential)");
}

const char* toString(RelevanceMode mode) { return mode == RelevanceMode::kPerPush ? "per_push" : "sequential"; }

}  // namespace phri
