#pragma once
/// @file
/// Simulated people against real ones: the distributions of push efficiency ρ = ‖u*‖²/‖u_H‖²,
/// push size ‖u_H‖, β̂ (both variants), pushes per task and the gaps between pushes, per
/// feature and relevance, side by side with two-sample KS statistics.

#include <string>
#include <vector>

#include <phri/experiment/offline_experiment.hpp>
#include <phri/experiment/people_calibration.hpp>
#include <phri/experiment/recorded_scoring.hpp>

namespace phri {

/// One value of one quantity, from one source, for a (feature, relevance) class.
struct ComparedValue {
  std::string source;     ///< "real" or "simulated"
  std::string quantity;   ///< rho, u_h_norm, beta_authors, beta_paper, pushes_per_task, gap
  std::string feature;    ///< the known feature; "all" for gap
  std::string relevance;  ///< "relevant", "irrelevant" or "all"
  double value = 0.0;
  std::string condition = "";  ///< what the pushing person was correcting (per-push quantities)
};

struct ComparisonRow {
  std::string quantity, feature, relevance;
  int real_samples = 0, simulated_samples = 0;
  double real_median = 0.0, simulated_median = 0.0;  ///< the simulated one composition-matched
  /// KS with the simulated values weighted so that the mix of what people were correcting
  /// (table, cup, human, accident) is the real class's: the experiment runs every condition
  /// equally often, the recordings do not. p from the effective sample size (Σw)²/Σw².
  double ks = 0.0, p_value = 1.0;
  double ks_unweighted = 0.0;  ///< the same without weights
};

/// The values of real pushes: `scored` (phri score-recorded's rows) and `runs` (one-feature runs,
/// observePushes). ρ and ‖u_H‖ count each distinct push once per feature (they do not depend
/// on the hypothesis space); β̂ every (push, space) row. Only converged u* give ρ and β̂.
std::vector<ComparedValue> realValues(const std::vector<ScoredFeature>& scored, const std::vector<ObservedRun>& runs);
/// The same from an offline experiment (a trial correcting f is a relevant run of the robot
/// that knows only f and an irrelevant one of each other one-feature robot).
std::vector<ComparedValue> simulatedValues(const OfflineResult& result);

/// A row per (quantity, feature, relevance) present in both.
std::vector<ComparisonRow> compareValues(const std::vector<ComparedValue>& values);

/// comparison.csv (the rows), distributions.csv (every value) and comparison.md into `dir`.
void writeComparison(const std::vector<ComparedValue>& values, const std::vector<ComparisonRow>& rows,
                     const std::string& dir, const std::string& title);

}  // namespace phri
