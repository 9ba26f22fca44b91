#pragma once
/// @file
/// Inference config (deploy/config/inference.yaml): β̂ variant and u* solver, the relevance
/// model file, the relevance mode (per push or sequential, with the filter's prior and switch
/// probability), the misspecification alarm's thresholds, the learning method and per-feature
/// gains.

#include <string>
#include <vector>

#include <phri/inference/beta_estimator.hpp>
#include <phri/inference/theta_learner.hpp>
#include <phri/util/schema.hpp>

namespace phri {

struct InferenceConfig {
  BetaEstimatorOptions estimator;
  std::string relevance_model_path;  ///< resolved relative to the config file
  RelevanceModel relevance;
  LearnerConfig learner;

  template <class V>
  void visit(V& v) {
    using namespace schema;
    v.section("beta", estimator, required());
    v.path("relevance_model", relevance_model_path, required());
    v.section("relevance", learner.relevance);  // optional: which P(r = 1) drives θ̂, the filter's parameters
    v.section("misspecification", learner.misspecification);  // optional: the alarm's thresholds
    v.section("learning", [&](V& s) {
      s.parsed("method", learner.method, parseLearningMethod);
      s("gains", learner.gains, required());
    }, required());
  }
};

/// Loads an inference config and the relevance model it names, with `overrides` ("key=value",
/// ConfigDocument) merged in first. Throws InputError naming the file and key.
InferenceConfig loadInferenceConfig(const std::string& path, const std::vector<std::string>& overrides = {});

/// The config shipped with phri (deploy/config/inference.yaml of the source or install tree).
std::string defaultInferenceConfigPath();

}  // namespace phri
