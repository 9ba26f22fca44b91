#pragma once
/// @file
/// The β-estimator's work for one push (Bobu et al. 2018, "Approximate Inference"): deform the
/// plan by the push, and per known feature compute ΔΦ_i, u*_H (eq. 5), β̂_i and
/// P(r = 1 | β̂_i).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <phri/features/feature_set.hpp>
#include <phri/inference/beta.hpp>
#include <phri/inference/optimal_correction.hpp>
#include <phri/inference/relevance_model.hpp>
#include <phri/trajectory/deformation.hpp>
#include <phri/util/schema.hpp>

namespace phri {

/// The named u* solver ("newton" or "ipopt"); throws InputError naming `where` otherwise.
std::unique_ptr<OptimalCorrectionSolver> makeCorrectionSolver(const std::string& name, const std::string& where);

struct BetaEstimatorOptions {
  BetaVariant variant = BetaVariant::kAuthors;
  std::string solver = "newton";  ///< "newton" (ProjectionSqpSolver) or "ipopt"
  CorrectionTolerances tolerances;

  /// The keys of the inference config's `beta:` section (util/schema.hpp).
  template <class V>
  void visit(V& v) {
    using namespace schema;
    v.parsed("variant", variant, parseBetaVariant);
    v.parsed("solver", solver, [](const std::string& name, const std::string& where) {
      makeCorrectionSolver(name, where);  // the solver's own list of names
      return name;
    });
    v("relative_constraint_tolerance", tolerances.relative_constraint, positive());
    v("stationarity_tolerance", tolerances.stationarity, positive());
    v("max_iterations", tolerances.max_iterations, atLeast(1));
  }
};

class BetaEstimator {
 public:
  /// `known` is the robot's hypothesis space; features that are not learnable() (efficiency)
  /// are left out of it. Throws InputError if the relevance model lacks a known feature, or
  /// was fitted for another β̂ variant.
  BetaEstimator(const FeatureSet& known, TrajectoryDeformation deformation, RelevanceModel relevance,
                BetaEstimatorOptions options);

  /// Estimates one push u_H (size dof) applied at trajectory time `push_time` to `plan`.
  /// Requires u_h of size plan.dof() and finite (the adapters and readers check: bus/lcm_arm, the
  /// recorded-push reader, the command line). Throws InputError for a push time that is not
  /// finite or lies before the trajectory's start.
  PushEstimate estimate(const Trajectory& plan, double push_time, const Eigen::VectorXd& u_h);
  /// The same with the deformation window given explicitly (as recorded data gives it):
  /// waypoints window_start .. window_start + n − 1 move. Throws InputError if they do not fit.
  PushEstimate estimateWithWindow(const Trajectory& plan, int window_start, const Eigen::VectorXd& u_h);

  /// Candidate features (FeatureSet of the task; non-learnable and known ones are left out):
  /// every estimate also carries their u*_H (PushEstimate::candidates), for the
  /// misspecification monitor. Empty by default.
  /// With a relevance model that has rival fits (RelevanceModel::rivals), each known feature's
  /// P(r | β̂) also weighs how well the other features explain the push, the candidates among
  /// them: the rival fits were made over every learnable feature of the task, so set the task's
  /// features here whenever the model uses rivals.
  void setCandidates(const FeatureSet& candidates);
  /// setCandidates(task_features) when something reads the candidates: the misspecification
  /// monitor (`for_monitor`) or this estimator's rival evidence (RelevanceModel::usesRivals).
  /// The services, the closed loop and the recorded scoring all decide through it.
  void setCandidatesWhenNeeded(const FeatureSet& task_features, bool for_monitor);
  const std::vector<std::string>& candidateNames() const { return candidate_names_; }

  const std::vector<std::string>& featureNames() const { return names_; }
  const TrajectoryDeformation& deformation() const { return deformation_; }
  const RelevanceModel& relevance() const { return relevance_; }
  const BetaEstimatorOptions& options() const { return options_; }

 private:
  PushEstimate estimateAt(const Trajectory& plan, std::optional<int> window_start, const Eigen::VectorXd& u_h);
  /// Adds each usable known feature's rival evidence to its log-likelihood ratio and P(r).
  void addRivalEvidence(PushEstimate& estimate) const;
  /// ΔΦ and u*_H (eq. 5) of feature i of `set`; no β̂.
  FeatureEstimate correctionFor(FeatureSet& set, int i, const std::string& name, const Trajectory& plan,
                                std::optional<int> window_start, const Eigen::VectorXd& u_h);

  FeatureSet known_;
  std::vector<std::string> names_;
  std::optional<FeatureSet> candidates_;
  std::vector<std::string> candidate_names_;
  TrajectoryDeformation deformation_;
  RelevanceModel relevance_;
  BetaEstimatorOptions options_;
  std::unique_ptr<OptimalCorrectionSolver> solver_;
};

}  // namespace phri
