#pragma once
/// @file
/// The BETA_ESTIMATE message (lcmtypes/beta_estimate_t.lcm, feature_estimate_t.lcm) as plain
/// values: per known feature of one push, ΔΦ_i, u*_H (eq. 5), β̂_i and P(r = 1 | β̂_i).

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace phri {

/// How the u*_H solve of one feature ended (feature_estimate_t::STATUS_*).
enum class CorrectionStatus {
  kConverged,        ///< constraint and stationarity tolerances met
  kNoFeatureChange,  ///< ΔΦ_i = 0: u* = 0 trivially; β̂ carries no information
  kNoPush,           ///< u_H = 0: nothing to explain
  kNotConverged,     ///< iteration limit hit; u is the last iterate and must not be trusted
  kUnreachable,      ///< the feature does not respond to the window (zero gradient) off target
};

/// "converged", "no_feature_change", ... as used in JSON and logs.
const char* toString(CorrectionStatus status);

/// The outcome of one u*_H solve (OptimalCorrectionSolver).
struct CorrectionResult {
  CorrectionStatus status = CorrectionStatus::kNotConverged;
  Eigen::VectorXd u;                 ///< u*_H, N·m
  double constraint_residual = 0.0;  ///< |Φ_i(ξ(u)) − Φ_i(ξ_H)|
  double stationarity = 0.0;         ///< ‖2u + λ∇c‖ at the multiplier that minimises it
  int iterations = 0;
  int evaluations = 0;               ///< feature value (+ gradient) evaluations
};

struct FeatureEstimate {
  std::string name;
  double delta_phi = 0.0;     ///< Φ_i(ξ_H) − Φ_i(ξ_R)
  Eigen::VectorXd u_star;     ///< u*_H, N·m
  double u_star_norm2 = 0.0;  ///< ‖u*_H‖², N²·m²
  double beta = 0.0;          ///< β̂_i; 0 unless status is converged
  double p_relevant = 0.0;    ///< P(r = 1 | β̂_i and the push's rivals); 0 unless status is converged (no learning)
  /// log P(β̂_i | r = 1) − log P(β̂_i | r = 0), plus the rival evidence when the relevance model has
  /// rival fits (RelevanceModel::rivalEvidence): the relevance filter's evidence; 0 unless converged
  double log_likelihood_ratio = 0.0;
  CorrectionResult correction;
  CorrectionStatus status() const { return correction.status; }
  bool usable() const { return correction.status == CorrectionStatus::kConverged; }
};

/// ρ = ‖u*_f‖² / ‖u_H‖² of one feature's estimate of a push; nullopt when the solve says
/// nothing (not converged, no push). A feature the push does not change (ΔΦ = 0) or cannot
/// reach explains none of it: ρ = 0.
inline std::optional<double> pushEfficiency(const FeatureEstimate& f, double u_h_norm2) {
  switch (f.status()) {
    case CorrectionStatus::kConverged:
      return std::clamp(f.u_star_norm2 / u_h_norm2, 0.0, 1.0);
    case CorrectionStatus::kNoFeatureChange:
    case CorrectionStatus::kUnreachable:
      return 0.0;
    case CorrectionStatus::kNotConverged:
    case CorrectionStatus::kNoPush:
      return std::nullopt;
  }
  return std::nullopt;
}

struct PushEstimate {
  std::optional<int> window_start;  ///< first deformed waypoint; nullopt: too close to the end
  double u_h_norm2 = 0.0;
  std::vector<FeatureEstimate> features;
  /// Features the robot does not know but the task defines (BetaEstimator::setCandidates):
  /// ΔΦ and u*_H only (β̂, P and the ratio stay 0), for the misspecification monitor.
  std::vector<FeatureEstimate> candidates;
  /// The deformed plan's last waypoint (its goal, rad): the learner's task key (a push on a
  /// plan with another goal starts a new task for the relevance filter). Empty when unknown.
  Eigen::VectorXd goal;
};

/// ρ of every feature of `estimate`, known and candidate, that the solves say something of
/// (pushEfficiency): the rival evidence's input.
inline std::map<std::string, double> pushEfficiencies(const PushEstimate& estimate) {
  std::map<std::string, double> efficiencies;
  for (const auto* list : {&estimate.features, &estimate.candidates}) {
    for (const FeatureEstimate& f : *list) {
      if (const auto rho = pushEfficiency(f, estimate.u_h_norm2)) efficiencies[f.name] = *rho;
    }
  }
  return efficiencies;
}

/// What the node publishes for one push.
struct BetaReport {
  int64_t utime = 0;            ///< utime of the peak sample the estimate is made from
  int64_t interaction_seq = 0;
  int64_t plan_id = -1;
  double trajectory_time = 0.0; ///< of the peak sample
  PushEstimate estimate;
};

}  // namespace phri
