#pragma once
/// @file
/// θ̂ over the robot's learnable features, updated from β-estimates (fixed or adaptive), and
/// the sequential relevance of each feature over the task's pushes (RelevanceFilter).

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include <phri/inference/beta_estimator.hpp>
#include <phri/inference/misspecification_monitor.hpp>
#include <phri/inference/relevance_filter.hpp>
#include <phri/inference/theta_update.hpp>

namespace phri {

struct LearnerConfig {
  LearningMethod method = LearningMethod::kAdaptive;
  std::map<std::string, LearningGains> gains;  ///< per feature name
  /// Which P(r = 1) drives eq. 13 (per push or the filter's posterior), and the filter.
  RelevanceFilterOptions relevance;
  /// The misspecification alarm over the task's pushes (ThetaLearnerNode).
  MisspecificationOptions misspecification;
};

struct ThetaUpdate {
  Eigen::VectorXd before;
  Eigen::VectorXd after;
  std::vector<ThetaStep> steps;  ///< per feature, in featureNames() order
  /// Per feature (featureNames() order): the push's P(r = 1 | β̂_t) and the filter's posterior
  /// P(r = 1 | β̂_1..β̂_t) after it; NaN for a feature the push did not estimate (not converged).
  Eigen::VectorXd p_relevant, p_sequential;
  bool changed() const { return before != after; }
};

class ThetaLearner {
 public:
  /// Throws InputError if a feature has no gains or sizes differ.
  ThetaLearner(std::vector<std::string> features, Eigen::VectorXd theta, LearnerConfig config);

  /// Applies one push's estimate: features the estimate lacks, or whose u* did not converge,
  /// are left unchanged (θ̂ and relevance posterior). The relevance filter is updated for every
  /// converged feature; the adaptive update uses its posterior in mode `sequential`, the push's
  /// own P otherwise. Returns what changed.
  ThetaUpdate update(const PushEstimate& estimate);
  /// A new task: the relevance filter back to its prior (θ̂ is kept).
  void startTask() { filter_.reset(); }
  const RelevanceFilter& filter() const { return filter_; }
  RelevanceFilter& filter() { return filter_; }

  const std::vector<std::string>& featureNames() const { return features_; }
  const Eigen::VectorXd& theta() const { return theta_; }
  void setTheta(const Eigen::VectorXd& theta);
  /// Grows the hypothesis space by `feature` with weight `theta` (an accepted suggestion of
  /// the misspecification monitor). Throws InputError if it is known already or has no gains.
  void addFeature(const std::string& feature, double theta);
  const LearnerConfig& config() const { return config_; }

 private:
  std::vector<std::string> features_;
  Eigen::VectorXd theta_;
  LearnerConfig config_;
  RelevanceFilter filter_;
};

}  // namespace phri
