#pragma once
/// @file
/// Config files of the β-estimator and θ-learner services (deploy/config/beta_estimator.yaml,
/// deploy/config/theta_learner.yaml). Errors name the file and key.

#include <string>
#include <vector>

#include <phri/config/inference_config.hpp>
#include <phri/config/sim_config.hpp>
#include <phri/task/task_file.hpp>

namespace phri {

struct BetaEstimatorServiceConfig {
  std::string source;
  Task task;                        ///< `task:` — robot, features, deformation
  InferenceConfig inference;        ///< `inference:` — β̂ variant, u* solver, relevance model
  std::vector<std::string> known;   ///< `known:` — the robot's hypothesis space
  int remembered_plans = 8;
  Channels channels;
};

struct ThetaLearnerServiceConfig {
  std::string source;
  InferenceConfig inference;        ///< gains and method (`method:` here overrides it)
  std::vector<std::string> known;   ///< the learned features, in THETA's order
  Eigen::VectorXd initial_theta;    ///< `initial_theta:`, one per known feature
  std::string state_file;           ///< `state_file:` θ̂ persisted here (relative to the working directory)
  double republish_period = 1.0;    ///< s between THETA republishes without a change
  Channels channels;
};

BetaEstimatorServiceConfig loadBetaEstimatorServiceConfig(const std::string& path);
ThetaLearnerServiceConfig loadThetaLearnerServiceConfig(const std::string& path);

}  // namespace phri
