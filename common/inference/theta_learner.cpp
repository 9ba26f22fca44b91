#include <phri/inference/theta_learner.hpp>

#include <algorithm>
#include <cmath>

#include <phri/util/error.hpp>

namespace phri {

ThetaLearner::ThetaLearner(std::vector<std::string> features, Eigen::VectorXd theta, LearnerConfig config)
    : features_(std::move(features)), config_(std::move(config)), filter_(config_.relevance) {
  for (const auto& name : features_) {
    if (!config_.gains.count(name)) throw InputError("learning gains", "none configured for feature '" + name + "'");
  }
  setTheta(theta);
}

void ThetaLearner::setTheta(const Eigen::VectorXd& theta) {
  if (theta.size() != static_cast<Eigen::Index>(features_.size())) {
    throw InputError("θ̂", "has " + std::to_string(theta.size()) + " weights for " +
                              std::to_string(features_.size()) + " learned features");
  }
  if (!theta.allFinite()) throw InputError("θ̂", "contains a non-finite weight");
  theta_ = theta;
}

void ThetaLearner::addFeature(const std::string& feature, double theta) {
  if (std::find(features_.begin(), features_.end(), feature) != features_.end()) {
    throw InputError("feature '" + feature + "'", "is already in the hypothesis space");
  }
  if (!config_.gains.count(feature)) throw InputError("learning gains", "none configured for feature '" + feature + "'");
  if (!std::isfinite(theta)) throw InputError("initial weight of '" + feature + "'", "is not finite");
  features_.push_back(feature);
  theta_.conservativeResize(theta_.size() + 1);
  theta_[theta_.size() - 1] = theta;
}

ThetaUpdate ThetaLearner::update(const PushEstimate& estimate) {
  ThetaUpdate result;
  result.before = theta_;
  const auto n = static_cast<Eigen::Index>(features_.size());
  result.p_relevant = result.p_sequential = Eigen::VectorXd::Constant(n, std::nan(""));
  for (size_t i = 0; i < features_.size(); ++i) {
    ThetaStep step;
    step.theta = theta_[i];
    step.weight = 0.0;
    for (const FeatureEstimate& f : estimate.features) {
      if (f.name != features_[i] || !f.usable()) continue;
      const LearningGains& gains = config_.gains.at(features_[i]);
      const double posterior = filter_.update(f.name, f.log_likelihood_ratio);
      result.p_relevant[static_cast<Eigen::Index>(i)] = f.p_relevant;
      result.p_sequential[static_cast<Eigen::Index>(i)] = posterior;
      const double p = config_.relevance.mode == RelevanceMode::kSequential ? posterior : f.p_relevant;
      step = config_.method == LearningMethod::kFixed ? fixedUpdate(theta_[i], f.delta_phi, gains)
                                                      : adaptiveUpdate(theta_[i], f.delta_phi, p, gains);
    }
    theta_[i] = step.theta;
    result.steps.push_back(step);
  }
  result.after = theta_;
  return result;
}

}  // namespace phri
