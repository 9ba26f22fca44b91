#pragma once
/// @file
/// The offline β̂ experiment of Bobu et al. (2018), "Offline β-estimation Experiments", with
/// simulated people: each corrects one feature once per trial on a robot that tracks its plan
/// without learning; every push is scored for every hypothesis space the robot could have.

#include <functional>
#include <string>
#include <vector>

#include <phri/experiment/experiment_setup.hpp>
#include <phri/experiment/participant.hpp>
#include <phri/inference/relevance_fit.hpp>
#include <phri/inference/relevance_model.hpp>

namespace phri {

struct OfflineOptions {
  int participants = 12;
  int trials = 3;
  uint64_t seed = 1;
  /// The features people are asked to correct (the paper's: table height, distance from the
  /// person, cup orientation); every non-empty subset of them is a hypothesis space.
  std::vector<std::string> features = {"table", "human", "cup"};
  /// Trajectory time window in which a person corrects each feature, s: anywhere that leaves
  /// the deformation window inside the plan, but for the distance from the person only where
  /// the arm is within the feature's radius of them (its first ~8 s on the study's task).
  double window_start = 1.0, window_end = 12.0, human_window_end = 7.0;
  ParticipantRanges ranges;
  /// Calibrated people only: also run trials of accidental bumps ("accident"), as the pilot did.
  bool accidents = true;
};

/// One trial: one person asked to correct one feature. The wrench person pushes once; a
/// calibrated person pushes until they stop (PersonPopulation::stop_probability) or the task ends.
struct OfflineTrial {
  int participant = 0;
  int trial = 0;
  std::string corrected;
  double judge_from = 0.0;   ///< s of trajectory time the person waited before correcting
  bool detected = false;     ///< the torque monitor saw a push and the estimators scored it
  double push_time = 0.0;    ///< trajectory time of the push's peak sample, s
  double push_duration = 0.0;
  double u_h_norm2 = 0.0;
  double peak_force = 0.0;   ///< N, ‖F‖ the person meant
  double wall_time = 0.0;
  int pushes = 0;            ///< pushes the estimators scored
  std::vector<double> push_times;  ///< trajectory time of each scored push's peak, s
};

/// One (push, hypothesis space, known feature) sample.
struct OfflineSample {
  int participant = 0;
  int trial = 0;
  int push = 0;              ///< index of the push within its trial
  std::string corrected;
  std::string known;         ///< the hypothesis space, names joined by '+'
  int known_count = 0;       ///< K
  std::string feature;
  bool relevant = false;     ///< feature == corrected
  double delta_phi = 0.0;
  double u_h_norm2 = 0.0;
  double u_star_norm2 = 0.0;
  double beta = 0.0;         ///< the configured variant's β̂
  double beta_authors = 0.0; ///< both variants, for comparison with real pushes
  double beta_paper = 0.0;
  std::string status;        ///< u*_H solver outcome
};

struct OfflineResult {
  std::vector<Participant> participants;
  std::vector<OfflineTrial> trials;
  std::vector<OfflineSample> samples;
  /// Every scored push's ρ for every learnable task feature (the first hypothesis space's known
  /// features and candidates), for fitChanceEfficiency.
  std::vector<EfficiencySample> efficiencies;
  RelevanceModel model;       ///< χ² fits of P(β̂ | r) to these samples, and the chance efficiencies
  struct Fit {
    std::string feature;
    bool relevant = false;
    ChiSquaredFit fit;
  };
  std::vector<Fit> fits;
};

/// What the people of a trial do: correct each of `options.features`, and — calibrated people only,
/// when `options.accidents` — bump the arm by accident ("accident").
std::vector<std::string> offlineConditions(const OfflineOptions& options, bool calibrated);

/// Runs every participant × corrected feature × trial in a ClosedLoop without learning and fits
/// the relevance model per feature (χ², loc 0, maximum likelihood) on the converged samples
/// with β̂ > 0. Features the experiment does not cover use the table's fits as the model's
/// default, as the shipped model does. `progress(done, total)` after every trial.
/// Throws InputError when a feature is not the task's, or a class has fewer than two samples.
OfflineResult runOfflineExperiment(const ExperimentSetup& setup, const OfflineOptions& options,
                                   const std::function<void(int, int)>& progress = {});

}  // namespace phri
