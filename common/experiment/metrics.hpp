#pragma once
/// @file
/// The online study's objective measures (Bobu et al. 2018, "Dependent Measures").

#include <Eigen/Core>
#include <vector>

#include <phri/inference/learner_node.hpp>

namespace phri {

/// The θ̂ vectors of a learner's successive states (for evaluation/run_summary's
/// thetaPathLength, the one definition of the θ̂ path length).
std::vector<Eigen::VectorXd> thetaVectors(const std::vector<ThetaState>& path);

/// Unlike evaluation/run_summary's regret (the features the person cares about, θ* ≠ 0), this
/// also counts the features the robot could learn: in the paper's tasks 2 and 4 the unintended
/// learning shows in the feature the person did not correct (θ*_i = 0), which the paper's
/// |Φ(ξ_θ*) − Φ(ξ_actual)| over the study's objective space includes.
struct StudyRegret {
  /// |Φ_i(ξ_θ*) − Φ_i(ξ_actual)| per task feature.
  Eigen::VectorXd feature_gap;
  /// Σ over the features the study's objectives use (the ones θ* or the robot could weigh) of
  /// feature_gap: the paper's regret in feature space |Φ(ξ_θ*) − Φ(ξ_actual)|.
  double features = 0.0;
  /// θ*ᵀΦ(ξ_actual) − θ*ᵀΦ(ξ_θ*), θ* over all task features (efficiency included).
  double cost = 0.0;
};

/// `theta_star` and the Φ vectors are per task feature; `counted` marks the features summed
/// into StudyRegret::features.
StudyRegret studyRegret(const Eigen::VectorXd& theta_star, const Eigen::VectorXd& phi_ideal, const Eigen::VectorXd& phi_actual,
              const std::vector<bool>& counted);

}  // namespace phri
