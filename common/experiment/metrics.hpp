#pragma once
/// @file
/// The online study's objective measures (Bobu et al. 2018, "Dependent Measures").

#include <Eigen/Core>
#include <vector>

#include "inference/learner_node.hpp"

namespace phri {

/// Length of the θ̂ path through weight space: Σ_k ‖θ̂_{k+1} − θ̂_k‖₂ over successive states.
double thetaPathLength(const std::vector<ThetaState>& path);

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
