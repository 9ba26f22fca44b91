#pragma once
/// @file
/// θ̂ over the robot's learnable features, updated from β-estimates (fixed or adaptive).

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "inference/beta_estimator.hpp"
#include "inference/theta_update.hpp"

namespace phri {

struct LearnerConfig {
  LearningMethod method = LearningMethod::kAdaptive;
  std::map<std::string, LearningGains> gains;  ///< per feature name
};

struct ThetaUpdate {
  Eigen::VectorXd before;
  Eigen::VectorXd after;
  std::vector<ThetaStep> steps;  ///< per feature, in featureNames() order
  bool changed() const { return before != after; }
};

class ThetaLearner {
 public:
  /// Throws InputError if a feature has no gains or sizes differ.
  ThetaLearner(std::vector<std::string> features, Eigen::VectorXd theta, LearnerConfig config);

  /// Applies one push's estimate: features the estimate lacks, or whose u* did not converge,
  /// are left unchanged. Returns what changed.
  ThetaUpdate update(const PushEstimate& estimate);

  const std::vector<std::string>& featureNames() const { return features_; }
  const Eigen::VectorXd& theta() const { return theta_; }
  void setTheta(const Eigen::VectorXd& theta);
  const LearnerConfig& config() const { return config_; }

 private:
  std::vector<std::string> features_;
  Eigen::VectorXd theta_;
  LearnerConfig config_;
};

}  // namespace phri
