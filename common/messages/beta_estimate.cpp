#include <phri/messages/beta_estimate.hpp>

namespace phri {

const char* toString(CorrectionStatus status) {
  switch (status) {
    case CorrectionStatus::kConverged: return "converged";
    case CorrectionStatus::kNoFeatureChange: return "no_feature_change";
    case CorrectionStatus::kNoPush: return "no_push";
    case CorrectionStatus::kNotConverged: return "not_converged";
    case CorrectionStatus::kUnreachable: return "unreachable";
  }
  return "unknown";
}

}  // namespace phri
