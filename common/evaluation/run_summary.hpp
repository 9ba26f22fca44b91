#pragma once
/// @file
/// What a recorded run did: the path the arm took, the θ̂ path, and the regret of the executed
/// motion against the motion the person wanted (Bobu et al. 2018, online study metrics).

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <phri/evaluation/arrival_detector.hpp>
#include <phri/features/feature_set.hpp>
#include <phri/messages/run_log.hpp>

namespace phri {

/// Σ_k ‖θ̂_{k+1} − θ̂_k‖ over consecutive states: the length of the θ̂ path through weight space
/// (the paper's second online metric). Zero for fewer than two states.
double thetaPathLength(const std::vector<Eigen::VectorXd>& path);

/// The executed trajectory: the arm's configurations at times t0, t0 + spacing, … up to `end`,
/// each the last sample at or before that time (ARM_STATUS at 100 Hz is far denser than the
/// 0.5 s spacing). Throws InputError when `arm` holds no sample at or before t0.
Eigen::MatrixXd sampleArmPath(const std::vector<ArmStatus>& arm, int64_t t0, int64_t end, double spacing);

/// Regret of an executed trajectory against the person's ideal one, over the features the
/// person cares about (θ* ≠ 0): the paper's |Φ(ξ_θ*) − Φ(ξ_actual)| per feature and summed, and
/// the cost regret θ*ᵀΦ(ξ_actual) − θ*ᵀΦ(ξ_θ*).
struct Regret {
  std::map<std::string, double> feature;  ///< |Φ_i(ξ_θ*) − Φ_i(ξ_actual)|
  double feature_total = 0.0;
  double cost = 0.0;
};
/// `theta_star` by feature name; `phi_*` are Φ over `names` (the same order).
Regret regret(const std::map<std::string, double>& theta_star, const std::vector<std::string>& names,
              const Eigen::VectorXd& phi_actual, const Eigen::VectorXd& phi_ideal);

/// One misspecification alarm of a run, from MISSPECIFICATION: the push of its task that raised
/// it, what the monitor suggested then, and the push that cleared it (none: it lasted to the
/// task's end or the log's).
struct AlarmEpisode {
  int raised_at_push = 0;
  std::string suggestion;
  std::optional<int> cleared_at_push;
};

struct RunSummary {
  int interactions = 0;                        ///< distinct pushes the β-estimator estimated
  std::vector<std::string> learned_features;   ///< θ̂'s features
  std::vector<Eigen::VectorXd> theta_path;     ///< θ̂ after each change, initial first
  double theta_path_length = 0.0;
  int64_t first_plan_utime = 0;                ///< start of the first plan: the task's t = 0
  std::optional<int64_t> arrival_utime;        ///< when the arm was at the goal and still
  double duration = 0.0;                       ///< s from the first plan to arrival (or the last sample)
  Eigen::MatrixXd executed;                    ///< the arm's path at the task spacing
  Eigen::VectorXd phi_executed;                ///< Φ(ξ_actual) per feature of `features`
  std::vector<AlarmEpisode> alarms;            ///< misspecification alarms, in order
};

/// Summarises `run`: θ̂ by THETA seq (republications ignored), interactions by seq, the
/// misspecification alarms (a verdict per push; a task boundary ends an alarm uncleared), the arm's
/// path from the first plan's start to arrival at `goal` (at least `duration` s of it), Φ over
/// `features`. Throws InputError naming `what` when the run has no plan or no arm samples.
RunSummary summariseRun(const RunLog& run, FeatureSet& features, const Eigen::VectorXd& goal, double duration,
                        double spacing, const std::string& what, ArrivalCriteria criteria = {});

}  // namespace phri
