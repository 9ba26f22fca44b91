#include <phri/inference/beta_estimator.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include <phri/inference/windowed_feature.hpp>
#include <phri/util/error.hpp>

namespace phri {
std::unique_ptr<OptimalCorrectionSolver> makeCorrectionSolver(const std::string& name, const std::string& where) {
  if (name == "newton") return std::make_unique<ProjectionSqpSolver>();
  if (name == "ipopt") return std::make_unique<IpoptCorrectionSolver>();
  throw InputError(where, "unknown u* solver '" + name + "' (newton, ipopt)");
}

BetaEstimator::BetaEstimator(const FeatureSet& known, TrajectoryDeformation deformation,
                             RelevanceModel relevance, BetaEstimatorOptions options)
    : known_(known.subset(known.learnableNames())),
      names_(known_.names()),
      deformation_(std::move(deformation)),
      relevance_(std::move(relevance)),
      options_(std::move(options)),
      solver_(makeCorrectionSolver(options_.solver, "u* solver")) {
  if (relevance_.variant != options_.variant) {
    throw InputError("relevance model", std::string("was fitted to the '") + toString(relevance_.variant) +
                                            "' β̂ variant but the estimator computes '" + toString(options_.variant) + "'");
  }
  for (const auto& name : names_) relevance_.of(name);  // throws for a feature without fits
}

PushEstimate BetaEstimator::estimate(const Trajectory& plan, double push_time, const Eigen::VectorXd& u_h) {
  if (!std::isfinite(push_time) || push_time < plan.times[0]) {
    throw InputError("push time", "must be finite and not before the trajectory's start");
  }
  return estimateAt(plan, deformation_.windowStart(plan, push_time), u_h);
}

PushEstimate BetaEstimator::estimateWithWindow(const Trajectory& plan, int window_start, const Eigen::VectorXd& u_h) {
  if (window_start < 1 || window_start + deformation_.window() > plan.numWaypoints()) {
    throw InputError("deformation window start", std::to_string(window_start) + " does not fit " +
                                                     std::to_string(deformation_.window()) + " waypoints after the start of a " +
                                                     std::to_string(plan.numWaypoints()) + "-waypoint trajectory");
  }
  return estimateAt(plan, window_start, u_h);
}

FeatureEstimate BetaEstimator::correctionFor(FeatureSet& set, int i, const std::string& name, const Trajectory& plan,
                                             std::optional<int> window_start, const Eigen::VectorXd& u_h) {
  FeatureEstimate f;
  f.name = name;
  f.u_star = Eigen::VectorXd::Zero(u_h.size());
  if (!window_start) {
    f.correction.status = CorrectionStatus::kNoFeatureChange;
    f.correction.u = f.u_star;
    return f;
  }
  WindowedFeature windowed(set.feature(i), set.kinematics(), plan.waypoints, *window_start, deformation_);
  f.delta_phi = windowed.value(u_h) - windowed.value(Eigen::VectorXd::Zero(u_h.size()));
  f.correction = solver_->solve(windowed, f.delta_phi, u_h, options_.tolerances);
  f.u_star = f.correction.u;
  f.u_star_norm2 = f.u_star.squaredNorm();
  return f;
}

void BetaEstimator::setCandidates(const FeatureSet& candidates) {
  FeatureSet learnable = candidates.subset(candidates.learnableNames());
  std::vector<std::string> others;
  for (const auto& name : learnable.names()) {
    if (std::find(names_.begin(), names_.end(), name) == names_.end()) others.push_back(name);
  }
  candidates_.reset();
  candidates_.emplace(learnable.subset(others));
  candidate_names_ = candidates_->names();
}

void BetaEstimator::setCandidatesWhenNeeded(const FeatureSet& task_features, bool for_monitor) {
  if (for_monitor || relevance_.usesRivals()) setCandidates(task_features);
}

void BetaEstimator::addRivalEvidence(PushEstimate& estimate) const {
  const std::map<std::string, double> efficiencies = pushEfficiencies(estimate);
  for (FeatureEstimate& f : estimate.features) {
    if (!f.usable()) continue;
    f.log_likelihood_ratio += relevance_.rivalEvidence(f.name, efficiencies);
    f.p_relevant = relevance_.probabilityRelevantGiven(f.log_likelihood_ratio);
  }
}

PushEstimate BetaEstimator::estimateAt(const Trajectory& plan, std::optional<int> window_start,
                                       const Eigen::VectorXd& u_h) {
  PHRI_EXPECT(u_h.size() == plan.dof(), "u_H has one torque per joint of the plan");
  PHRI_EXPECT(u_h.allFinite(), "u_H is finite");
  PushEstimate estimate;
  estimate.u_h_norm2 = u_h.squaredNorm();
  estimate.window_start = window_start;
  estimate.goal = plan.goal();
  // K of the authors' β̂: the size of the hypothesis space; k of the paper's: the action's.
  const int dimension = options_.variant == BetaVariant::kAuthors ? static_cast<int>(names_.size())
                                                                 : static_cast<int>(u_h.size());
  for (int i = 0; i < known_.size(); ++i) {
    FeatureEstimate f = correctionFor(known_, i, names_[static_cast<size_t>(i)], plan, estimate.window_start, u_h);
    if (f.usable()) {
      f.beta = betaHat(options_.variant, estimate.u_h_norm2, f.u_star_norm2, dimension);
      // The fits of a robot with this many known features, if the model has them (by_k).
      const int k = static_cast<int>(names_.size());
      f.log_likelihood_ratio = relevance_.logLikelihoodRatio(f.name, f.beta, k);
      f.p_relevant = relevance_.probabilityRelevant(f.name, f.beta, k);
    }
    estimate.features.push_back(f);
  }
  for (int i = 0; candidates_ && i < candidates_->size(); ++i) {
    estimate.candidates.push_back(
        correctionFor(*candidates_, i, candidate_names_[static_cast<size_t>(i)], plan, estimate.window_start, u_h));
  }
  if (relevance_.usesRivals()) addRivalEvidence(estimate);
  return estimate;
}

}  // namespace phri
