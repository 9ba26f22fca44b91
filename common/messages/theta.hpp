#pragma once
/// @file
/// The THETA message (lcmtypes/theta_t.lcm) as a plain value: θ̂, the learning method and
/// relevance mode that produced it, and the relevance filter's state.

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <phri/messages/misspecification.hpp>
#include <phri/messages/task_switch.hpp>

namespace phri {

/// How θ̂ is updated from a correction (theta_update.hpp): fixed (eq. 14) or adaptive (eq. 13).
enum class LearningMethod { kFixed, kAdaptive };
LearningMethod parseLearningMethod(const std::string& text, const std::string& where);
const char* toString(LearningMethod method);

/// Which P(r = 1) drives the adaptive update (relevance_filter.hpp).
enum class RelevanceMode {
  kPerPush,     ///< the paper: P(r = 1 | β̂_t) of the push alone
  kSequential,  ///< the posterior of this filter
};
/// "per_push" or "sequential"; throws InputError naming `where` otherwise.
RelevanceMode parseRelevanceMode(const std::string& text, const std::string& where);
const char* toString(RelevanceMode mode);

/// θ̂ as published and persisted.
struct ThetaState {
  int64_t utime = 0;            ///< utime of the estimate that produced it
  int64_t seq = 0;              ///< increments on every change, across restarts
  int64_t interaction_seq = -1; ///< the push behind the last change; -1 for the initial θ̂
  std::vector<std::string> features;
  Eigen::VectorXd theta;
  LearningMethod method = LearningMethod::kAdaptive;
  RelevanceMode relevance_mode = RelevanceMode::kPerPush;  ///< the learner's (not persisted)
  /// Per feature (features order), of the last push applied: its own P(r = 1 | β̂) (NaN: none
  /// yet, or its u* did not converge) and the filter's posterior now (the prior before a push).
  Eigen::VectorXd p_relevant, p_sequential;
  /// The relevance filter's state (RelevanceFilter::logOdds) and the goal of its task (empty:
  /// unknown, e.g. an old state file; the next push then continues the filter).
  std::map<std::string, double> relevance_log_odds;
  Eigen::VectorXd task_goal;
  /// The TASK the learner switched to last (-1: none, the configured task) and its utime:
  /// estimates from before it are not learned from. Persisted, not published.
  int64_t task_id = -1;
  int64_t task_utime = -1;
  /// A TASK heard and not yet started: it starts at the first push on a plan to its goal
  /// (ThetaLearnerNode::onTask). Persisted, not published.
  std::optional<TaskSwitch> pending_task;
  /// The misspecification monitor's evidence within the task (empty: none yet, or an old state
  /// file). Persisted, not published.
  MisspecificationEvidence misspecification;
};

}  // namespace phri
