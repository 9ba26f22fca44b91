#include <phri/experiment/push_inference.hpp>

#include <phri/util/error.hpp>

namespace phri {

PushInference inferPush(const Task& task, const Trajectory& plan, double push_time, const Eigen::VectorXd& u_h,
                        const std::vector<std::string>& known, const Eigen::VectorXd& theta, const InferenceConfig& config) {
  if (plan.dof() != task.robot->dof()) {
    throw InputError("plan", "waypoints have " + std::to_string(plan.dof()) + " joints; the task's robot has " +
                                 std::to_string(task.robot->dof()));
  }
  if (u_h.size() != plan.dof()) {
    throw InputError("u_h", "has " + std::to_string(u_h.size()) + " torques for a " + std::to_string(plan.dof()) + "-joint arm");
  }
  if (!u_h.allFinite()) throw InputError("u_h", "has a torque that is not finite");
  const FeatureSet all = task.featureSet();
  BetaEstimator estimator(all.subset(known.empty() ? all.learnableNames() : known),
                          TrajectoryDeformation(task.deformation_window, task.deformation_mu), config.relevance,
                          config.estimator);
  PushInference out;
  out.estimate = estimator.estimate(plan, push_time, u_h);
  out.features = estimator.featureNames();
  Eigen::VectorXd before = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(out.features.size()));
  if (theta.size() > 0) {
    if (theta.size() != before.size()) {
      throw InputError("theta", "has " + std::to_string(theta.size()) + " weights for " + std::to_string(before.size()) +
                                    " known learnable features");
    }
    before = theta;
  }
  LearnerConfig fixed_config = config.learner, adaptive_config = config.learner;
  fixed_config.method = LearningMethod::kFixed;
  adaptive_config.method = LearningMethod::kAdaptive;
  ThetaLearner fixed(out.features, before, fixed_config), adaptive(out.features, before, adaptive_config);
  fixed.update(out.estimate);
  adaptive.update(out.estimate);
  out.theta_fixed = fixed.theta();
  out.theta_adaptive = adaptive.theta();
  return out;
}

}  // namespace phri
