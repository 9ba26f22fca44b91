#pragma once
// Helpers shared by the tests of common/inference and of its LCM conversions (bus/lcm_inference):
// the default task and inference config, pushes, hand-computed relevance posteriors, β̂ reports,
// and the estimator and learner nodes wired to the default task.
#include <Eigen/Core>
#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

#include <phri/config/inference_config.hpp>
#include <phri/inference/beta_estimator.hpp>
#include <phri/inference/estimator_node.hpp>
#include <phri/inference/theta_learner.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/log_odds.hpp>
#include "test_support.hpp"

namespace phri::test {

// ---------------------------------------------------------------- the default task

struct Fixture {
  Task task = loadTask(test::defaultTask());
  InferenceConfig config = loadInferenceConfig(defaultInferenceConfigPath());
  TrajectoryDeformation deformation{task.deformation_window, task.deformation_mu};
  Trajectory plan = task.straightLine();
  FeatureSet features = task.featureSet();
};

inline Eigen::VectorXd push(std::initializer_list<double> values) {
  Eigen::VectorXd u(values.size());
  int i = 0;
  for (double v : values) u[i++] = v;
  return u;
}

// ---------------------------------------------------------------- the relevance filter

/// The forward recursion in probability space, as one would do it by hand.
inline double byHand(double prior, double s, const std::vector<double>& likelihood_ratios) {
  double p = prior;
  for (size_t t = 0; t < likelihood_ratios.size(); ++t) {
    if (t > 0) p = (1 - s) * p + s * (1 - p);
    p = p * likelihood_ratios[t] / (p * likelihood_ratios[t] + (1 - p));
  }
  return p;
}

// ---------------------------------------------------------------- β̂ reports for the θ-learner

inline FeatureEstimate feature(const std::string& name, double delta_phi, double llr, CorrectionStatus status) {
  FeatureEstimate f;
  f.name = name;
  f.delta_phi = delta_phi;
  f.log_likelihood_ratio = llr;
  f.p_relevant = logistic(llr);
  f.beta = 1.0;
  f.correction.status = status;
  return f;
}

inline BetaReport report(int64_t utime, double llr, const Eigen::VectorXd& goal,
                         CorrectionStatus status = CorrectionStatus::kConverged) {
  BetaReport r;
  r.utime = utime;
  r.interaction_seq = utime;
  r.estimate.goal = goal;
  r.estimate.features = {feature("table", -0.05, llr, status)};
  return r;
}

inline LearnerConfig sequentialConfig() {
  LearnerConfig config = loadInferenceConfig(defaultInferenceConfigPath()).learner;
  config.method = LearningMethod::kAdaptive;
  config.relevance.mode = RelevanceMode::kSequential;
  return config;
}

inline const Eigen::VectorXd kGoalA = Eigen::VectorXd::Constant(7, 1.0);
inline const Eigen::VectorXd kGoalB = Eigen::VectorXd::Constant(7, 1.5);

// ---------------------------------------------------------------- the services' nodes

struct Nodes {
  Task task = loadTask(test::defaultTask());
  InferenceConfig config = loadInferenceConfig(defaultInferenceConfigPath());
  BetaEstimatorNode estimator{BetaEstimator(task.featureSet().subset({"table", "cup"}),
                                            TrajectoryDeformation(task.deformation_window, task.deformation_mu),
                                            config.relevance, config.estimator)};
  TimedPlan plan() const {
    TimedPlan p;
    p.plan_id = 3;
    p.start_utime = 1'000'000;
    p.trajectory = task.straightLine();
    return p;
  }
};

inline InteractionEvent event(int64_t seq, int64_t utime, InteractionEvent::Phase phase, double scale,
                              int64_t plan_id = 3) {
  InteractionEvent e;
  e.seq = seq;
  e.utime = utime;
  e.plan_id = plan_id;
  e.trajectory_time = 4.0 + 1e-6 * (utime - 5'000'000);
  e.u_h = scale * (Eigen::VectorXd(7) << 0.5, 6.0, -0.3, 5.0, -0.2, 1.0, -0.1).finished();
  e.q = Eigen::VectorXd::Zero(7);
  e.phase = phase;
  return e;
}

/// The estimate of one push on n.plan(): its start at 5 s, its end 10 ms later.
inline BetaReport onePush(Nodes& n) {
  if (auto refused = n.estimator.onPlan(n.plan()).ignored) throw std::runtime_error("plan refused: " + *refused);
  n.estimator.onInteraction(event(1, 5'000'000, InteractionEvent::Phase::kStart, 1.0));
  return n.estimator.onInteraction(event(1, 5'010'000, InteractionEvent::Phase::kEnd, 0.1)).report.value();
}

}  // namespace phri::test
