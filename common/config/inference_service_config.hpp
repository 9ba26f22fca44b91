#pragma once
/// @file
/// Config files of the β-estimator and θ-learner services (deploy/config/beta_estimator.yaml,
/// deploy/config/theta_learner.yaml). Errors name the file and key.

#include <string>
#include <vector>

#include <phri/config/inference_config.hpp>
#include <phri/config/sim_config.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/schema.hpp>

namespace phri {

struct BetaEstimatorServiceConfig {
  std::string source;
  Task task;                        ///< `task:` — robot, features, deformation
  InferenceConfig inference;        ///< `inference:` — β̂ variant, u* solver, relevance model
  std::vector<std::string> known;   ///< `known:` — the robot's hypothesis space
  int remembered_plans = 8;
  Channels channels;

  template <class V>
  void visit(V& v) {
    using namespace schema;
    v.file("task", task, loadTask, required());
    v.file("inference", inference, [](const std::string& p) { return loadInferenceConfig(p); }, required());
    // After `task`, over its value: the deformation's sign follows the driver's torque sign
    // (docs/driver-contract.md): the simulator's + pushes toward +q, Kinova's data the other way.
    v("deformation_mu", task.deformation_mu);
    v.require(task.deformation_mu != 0.0, "deformation_mu", "must be non-zero");
    v("known", known, required() & nonEmpty());
    v("remembered_plans", remembered_plans, atLeast(1));
    v("channel_prefix", channels.prefix);
  }
};

struct ThetaLearnerServiceConfig {
  std::string source;
  InferenceConfig inference;        ///< gains and method (`method:` here overrides it)
  std::vector<std::string> known;   ///< the learned features, in THETA's order
  Eigen::VectorXd initial_theta;    ///< `initial_theta:`, one per known feature (default 0)
  std::string state_file;           ///< `state_file:` θ̂ persisted here (relative to the config file)
  double republish_period = 1.0;    ///< s between THETA republishes without a change
  Channels channels;

  template <class V>
  void visit(V& v) {
    using namespace schema;
    v.file("inference", inference, [](const std::string& p) { return loadInferenceConfig(p); }, required());
    // After `inference`, over its values.
    v.parsed("method", inference.learner.method, parseLearningMethod);
    v.parsed("relevance_mode", inference.learner.relevance.mode, parseRelevanceMode);
    v("known", known, required() & nonEmpty());
    v("initial_theta", initial_theta, size(static_cast<int>(known.size())));
    v.path("state_file", state_file);
    v("republish_period", republish_period, positive());
    v("channel_prefix", channels.prefix);
  }
};

/// Each loader merges `overrides` ("key=value", ConfigDocument) into the file before reading it.
BetaEstimatorServiceConfig loadBetaEstimatorServiceConfig(const std::string& path,
                                                          const std::vector<std::string>& overrides = {});
ThetaLearnerServiceConfig loadThetaLearnerServiceConfig(const std::string& path,
                                                        const std::vector<std::string>& overrides = {});

}  // namespace phri
