#pragma once
/// @file
/// Inference config (deploy/config/inference.yaml): β̂ variant and u* solver, the relevance
/// model file, the relevance mode (per push or sequential, with the filter's prior and switch
/// probability), the learning method and per-feature gains.

#include <string>

#include <phri/inference/beta_estimator.hpp>
#include <phri/inference/theta_learner.hpp>

namespace phri {

struct InferenceConfig {
  BetaEstimatorOptions estimator;
  std::string relevance_model_path;  ///< resolved relative to the config file
  RelevanceModel relevance;
  LearnerConfig learner;
};

/// Loads an inference config and the relevance model it names. Throws InputError naming the
/// file and key.
InferenceConfig loadInferenceConfig(const std::string& path);

/// The config shipped with phri (deploy/config/inference.yaml of the source or install tree).
std::string defaultInferenceConfigPath();

}  // namespace phri
