#pragma once
/// @file
/// One push's inference, as `phri infer` reports it: the β-estimator on the push (ΔΦ_i, u*_H,
/// β̂_i, P(r = 1 | β̂_i) per known feature) and the θ̂ that the fixed (eq. 14) and the adaptive
/// (eq. 13) learner make of it from a given θ̂. Shared by the command line and the Python module.

#include <string>
#include <vector>

#include <phri/config/inference_config.hpp>
#include <phri/task/task_file.hpp>

namespace phri {

struct PushInference {
  PushEstimate estimate;               ///< per known feature, in `features` order
  std::vector<std::string> features;   ///< the known learnable features θ̂ is over
  Eigen::VectorXd theta_fixed;         ///< θ̂ after the push, fixed learner
  Eigen::VectorXd theta_adaptive;      ///< θ̂ after the push, adaptive learner
};

/// Infers one push u_H (N·m, size dof) at trajectory time `push_time` (s) on `plan` (the
/// trajectory being tracked, ξ_R) with the task's deformation and `config`'s estimator,
/// relevance model and learner gains. `known`: the hypothesis space (empty: every learnable task
/// feature); `theta`: θ̂ before the push, one per known learnable feature (empty: zeros).
/// Throws InputError naming the plan, u_h, theta or the feature when an input does not fit.
PushInference inferPush(const Task& task, const Trajectory& plan, double push_time, const Eigen::VectorXd& u_h,
                        const std::vector<std::string>& known, const Eigen::VectorXd& theta, const InferenceConfig& config);

}  // namespace phri
