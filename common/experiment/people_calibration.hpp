#pragma once
/// @file
/// Estimates a PersonPopulation from recorded real pushes (`phri calibrate-people`).

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include <phri/formats/recorded_pushes.hpp>
#include <phri/sim/person_model.hpp>
#include <phri/task/task_file.hpp>

namespace phri {

/// One distinct physical push (a recording re-scored for several hypothesis spaces counts once).
struct ObservedPush {
  int participant = -1;
  std::string corrected;     ///< intended feature, or "accident"
  /// cos² between the push and the steepest descent of the intended feature through the
  /// deformation (linearised ‖u*‖²/‖u_H‖²); -1 for an accident.
  double rho = -1.0;
  double magnitude = 0.0;    ///< ‖u_H‖, N·m
  double detectable = 0.0;   ///< the smallest ‖u_H‖ along this direction the recording could hold, N·m
  /// Unit vector, displacement space: the ignored part e (a correction) or the whole direction
  /// (an accident).
  Eigen::VectorXd direction;
};

/// One recorded run of a robot that knew one feature.
struct ObservedRun {
  int participant = -1;
  std::string run;
  std::string corrected;
  bool relevant = false;      ///< the robot knew the corrected feature
  int pushes = 0;
  double first_push_time = -1.0;  ///< s of trajectory time; -1 when not recorded
  std::vector<double> gaps;       ///< s between consecutive pushes
};

struct CalibrationData {
  std::vector<ObservedPush> pushes;
  std::vector<ObservedRun> runs;
  int participants = 0;
  int records = 0;                   ///< records used (before merging re-scorings)
  std::vector<std::string> skipped;  ///< one line per record left out, and why
};

/// The one-feature runs of `data` with a recorded push order (`index`), of the people
/// `include` selects: push counts, first push times and gaps.
std::vector<ObservedRun> observeRuns(const RecordedPushFile& data, const std::function<bool(int)>& include = {});

/// Measures every distinct push of `data` against `task` (its features and deformation, whose μ
/// must be the recordings' torque sign). `include(participant)` selects people (a split).
/// `thresholds` (N·m per joint, may be empty) are those the recordings were detected with.
CalibrationData observePushes(const RecordedPushFile& data, const Task& task, const std::function<bool(int)>& include = {},
                              const Eigen::VectorXd& thresholds = Eigen::VectorXd());

struct CalibrationOptions {
  /// A feature gets its own mean (efficiency, magnitude) with at least this many pushes …
  int min_feature_pushes = 10;
  /// … and its own residual direction with at least this many (a 7×7 covariance).
  int min_residual_pushes = 20;
  double push_duration = 0.5;   ///< s, not in the recordings: PersonPopulation::push_duration
  double release_margin = 0.2;  ///< s
  /// The torque monitor's thresholds the recordings were made with (Bobu et al. 2018 and the
  /// authors' code), N·m: every pilot push exceeds one of them by a factor 1.002 or more.
  Eigen::VectorXd detection_thresholds = (Eigen::VectorXd(7) << 4.0, 5.0, 3.0, 4.0, 1.5, 1.5, 1.5).finished();
};

/// Fits the population. Estimators, each closed-form and deterministic:
/// - efficiency logit(ρ): per-feature means, then a one-way random-effects model over
///   participants by the method of moments (unbalanced ANOVA: σ²_w = MSW,
///   τ² = max(0, (MSB − MSW)/n₀)), the standard estimator when groups have unequal sizes;
/// - magnitude ln‖u‖: a recorded push is one that exceeded a threshold, so the per-feature
///   means and the total sd are the maximum-likelihood fit of a normal truncated below at each
///   push's own detectable size (ln detectable); the total variance is split into between- and
///   within-person parts in the proportion the ANOVA above finds;
/// - residual and accident directions: sample mean and covariance of the unit vectors;
/// - first push time and gaps: log-normal maximum likelihood (mean and sd of the logs);
/// - stop probability: the geometric maximum-likelihood estimate, runs / pushes, over the
///   one-feature runs.
/// Throws InputError when there are too few pushes or runs to fit.
PersonPopulation fitPopulation(const CalibrationData& data, const CalibrationOptions& options = {});

/// Mean and the method-of-moments between- and within-group sd of `values` grouped by `groups`.
struct RandomEffectFit {
  double mean = 0.0, between_sd = 0.0, within_sd = 0.0;
};
RandomEffectFit fitOneWayRandomEffects(const std::vector<double>& values, const std::vector<int>& groups);

}  // namespace phri
