#pragma once
/// @file
/// The θ-learner service's logic, without LCM: owns θ̂, applies each β-estimate once, keeps θ̂
/// on disk so a restarted learner resumes where it stopped.

#include <optional>
#include <string>

#include "inference/estimator_node.hpp"
#include "inference/theta_learner.hpp"

namespace phri {

/// θ̂ as published and persisted.
struct ThetaState {
  int64_t utime = 0;            ///< utime of the estimate that produced it
  int64_t seq = 0;              ///< increments on every change, across restarts
  int64_t interaction_seq = -1; ///< the push behind the last change; -1 for the initial θ̂
  std::vector<std::string> features;
  Eigen::VectorXd theta;
  LearningMethod method = LearningMethod::kAdaptive;
};

/// θ̂ on disk: a small JSON file, written atomically (temporary file, then rename).
void saveThetaState(const ThetaState& state, const std::string& path);
/// Reads a θ̂ file; throws InputError naming it when it is unreadable or malformed.
ThetaState loadThetaState(const std::string& path);

class ThetaLearnerNode {
 public:
  /// Starts from `initial` unless `state_path` (may be empty) holds a θ̂ for the same features,
  /// which it resumes. A state file for other features is an InputError naming it.
  ThetaLearnerNode(ThetaLearner learner, std::string state_path);

  struct Result {
    std::optional<ThetaState> changed;   ///< θ̂ after a change (persisted before it is returned)
    std::optional<std::string> dropped;  ///< why the estimate was ignored; state untouched
    ThetaUpdate update;                  ///< per-feature detail when applied
  };
  /// One β-estimate: applied once, in utime order (a push is known by its utime: a restarted
  /// monitor counts seqs from 1 again); dropped unless it names exactly the learner's features.
  Result onEstimate(const BetaReport& report);

  /// A THETA heard on the bus (e.g. from this learner before a restart that lost its file):
  /// adopted when it is for the same features and newer (higher seq) than ours. Returns whether
  /// it was.
  bool adopt(const ThetaState& heard);

  const ThetaState& state() const { return state_; }
  bool resumed() const { return resumed_; }

 private:
  ThetaLearner learner_;
  std::string state_path_;
  ThetaState state_;
  bool resumed_ = false;
};

}  // namespace phri
