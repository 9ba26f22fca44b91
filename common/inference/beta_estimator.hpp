#pragma once
/// @file
/// The β-estimator's work for one push (Bobu et al. 2018, "Approximate Inference"): deform the
/// plan by the push, and per known feature compute ΔΦ_i, u*_H (eq. 5), β̂_i and
/// P(r = 1 | β̂_i).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "features/feature_set.hpp"
#include "inference/beta.hpp"
#include "inference/optimal_correction.hpp"
#include "inference/relevance_model.hpp"
#include "trajectory/deformation.hpp"

namespace phri {

struct FeatureEstimate {
  std::string name;
  double delta_phi = 0.0;     ///< Φ_i(ξ_H) − Φ_i(ξ_R)
  Eigen::VectorXd u_star;     ///< u*_H, N·m
  double u_star_norm2 = 0.0;  ///< ‖u*_H‖², N²·m²
  double beta = 0.0;          ///< β̂_i; 0 unless status is converged
  double p_relevant = 0.0;    ///< P(r = 1 | β̂_i); 0 unless status is converged (no learning)
  /// log P(β̂_i | r = 1) − log P(β̂_i | r = 0), the relevance filter's evidence; 0 unless converged
  double log_likelihood_ratio = 0.0;
  CorrectionResult correction;
  CorrectionStatus status() const { return correction.status; }
  bool usable() const { return correction.status == CorrectionStatus::kConverged; }
};

struct PushEstimate {
  std::optional<int> window_start;  ///< first deformed waypoint; nullopt: too close to the end
  double u_h_norm2 = 0.0;
  std::vector<FeatureEstimate> features;
  /// The deformed plan's last waypoint (its goal, rad): the learner's task key (a push on a
  /// plan with another goal starts a new task for the relevance filter). Empty when unknown.
  Eigen::VectorXd goal;
};

struct BetaEstimatorOptions {
  BetaVariant variant = BetaVariant::kAuthors;
  std::string solver = "newton";  ///< "newton" (ProjectionSqpSolver) or "ipopt"
  CorrectionTolerances tolerances;
};

class BetaEstimator {
 public:
  /// `known` is the robot's hypothesis space; features that are not learnable() (efficiency)
  /// are left out of it. Throws InputError if the relevance model lacks a known feature, or
  /// was fitted for another β̂ variant.
  BetaEstimator(const FeatureSet& known, TrajectoryDeformation deformation, RelevanceModel relevance,
                BetaEstimatorOptions options);

  /// Estimates one push u_H (size dof) applied at trajectory time `push_time` to `plan`.
  /// Throws InputError for a push of the wrong size, non-finite values or a negative time.
  PushEstimate estimate(const Trajectory& plan, double push_time, const Eigen::VectorXd& u_h);
  /// The same with the deformation window given explicitly (as recorded data gives it):
  /// waypoints window_start .. window_start + n − 1 move. Throws InputError if they do not fit.
  PushEstimate estimateWithWindow(const Trajectory& plan, int window_start, const Eigen::VectorXd& u_h);

  const std::vector<std::string>& featureNames() const { return names_; }
  const TrajectoryDeformation& deformation() const { return deformation_; }
  const RelevanceModel& relevance() const { return relevance_; }
  const BetaEstimatorOptions& options() const { return options_; }

 private:
  PushEstimate estimateAt(const Trajectory& plan, std::optional<int> window_start, const Eigen::VectorXd& u_h);

  FeatureSet known_;
  std::vector<std::string> names_;
  TrajectoryDeformation deformation_;
  RelevanceModel relevance_;
  BetaEstimatorOptions options_;
  std::unique_ptr<OptimalCorrectionSolver> solver_;
};

/// The named u* solver ("newton" or "ipopt"); throws InputError naming `where` otherwise.
std::unique_ptr<OptimalCorrectionSolver> makeCorrectionSolver(const std::string& name, const std::string& where);

}  // namespace phri
