#pragma once
/// @file
/// Re-scores recorded human pushes with phri's production β-estimator, one row per push and
/// known feature, beside the authors' own logged values.

#include <map>
#include <string>
#include <vector>

#include <phri/config/inference_config.hpp>
#include <phri/inference/misspecification_monitor.hpp>
#include <phri/inference/relevance_fit.hpp>
#include <phri/formats/recorded_pushes.hpp>
#include <phri/task/task_file.hpp>

namespace phri {

struct ScoredFeature {
  int push = 0;                  ///< the record's index in the file
  int participant = -1;
  std::string run;               ///< the record's run (with participant, the filter's task)
  std::string corrected;         ///< what the person was correcting (a feature or "accident")
  std::string feature;
  bool relevant = false;         ///< the person was correcting this feature
  int known_count = 0;           ///< K, the size of the hypothesis space
  double delta_phi = 0.0;
  double authors_delta_phi = 0.0;
  double u_h_norm2 = 0.0;
  double u_star_norm2 = 0.0;
  double beta_authors = 0.0;     ///< ours, authors' formula
  double beta_paper = 0.0;       ///< ours, eq. 8
  /// Ours, in `variant`: beta_authors or beta_paper.
  double beta(BetaVariant variant) const { return variant == BetaVariant::kAuthors ? beta_authors : beta_paper; }
  double authors_beta = 0.0;     ///< theirs, as logged
  double authors_weight = 0.0;   ///< their solved relevance weight w_i
  double p_relevant = 0.0;       ///< P(r = 1 | β̂) of the configured variant and model
  double log_likelihood_ratio = 0.0;  ///< log P(β̂ | r = 1) − log P(β̂ | r = 0); 0 unless converged
  /// The relevance filter's posterior after this push given the earlier pushes of the same
  /// participant and run (records in index order; the config's prior and switch probability).
  /// A push whose u* did not converge leaves it where the earlier pushes put it.
  double p_relevant_sequential = 0.0;
  int run_position = 0;          ///< this push's place among its run's scored pushes, 0 = first
  /// The push's ρ for every feature of the task with a converged u*, known or not, when the
  /// relevance model weighs rivals (RelevanceModel::rivals); empty otherwise.
  std::map<std::string, double> push_efficiencies;
  CorrectionStatus status = CorrectionStatus::kNotConverged;
  /// ‖u*‖² the authors' β̂ implies: β = K x / (2(‖u_H‖² − x)) ⇒ x = 2β‖u_H‖² / (K + 2β).
  double authorsImpliedUStarNorm2() const { return 2 * authors_beta * u_h_norm2 / (known_count + 2 * authors_beta); }
};

/// Scores every push of `data` against `task`'s features (the deformation window and μ of the
/// task; the window start from each record) with `config`'s estimator and relevance model, and
/// the sequential posterior over each (participant, run) (RelevanceFilter). Rows in file order.
std::vector<ScoredFeature> scoreRecordedPushes(const RecordedPushFile& data, const Task& task,
                                               const InferenceConfig& config);

/// `rows` (scoreRecordedPushes) with each participant's P(r | β̂), log-likelihood ratio and
/// sequential posterior recomputed from a relevance model fitted on the other participants'
/// converged rows (leave-one-participant-out, fitRelevance with `fit`; the β̂ variant is the
/// estimator's): what the model gives a person it has not seen. The config's prior, default
/// fit and monotone hold are kept. When the config's model weighs rivals, the chance
/// efficiencies and rival fits are fitted on the other participants' pushes too. Throws
/// InputError when the others' rows cannot be fitted.
std::vector<ScoredFeature> rescoreHeldOut(const std::vector<ScoredFeature>& rows, const InferenceConfig& config,
                                          RelevanceFitOptions fit = {});

/// One recorded push's efficiency ρ = ‖u*_f‖²/‖u_H‖² for a feature the robot did not know.
struct CandidateEvidence {
  int push = 0;                  ///< the record's index in the file
  std::string feature;
  CorrectionStatus status = CorrectionStatus::kNotConverged;
  double rho = 0.0;              ///< 0 unless converged
};

/// The misspecification monitor's verdict over one recorded (participant, run).
struct RunSuggestion {
  int participant = -1;
  std::string run;
  std::vector<std::string> known;
  std::string corrected;
  int pushes = 0;                ///< the run's pushes
  MisspecificationVerdict verdict;  ///< after the run's last push
  int first_alarm_push = -1;     ///< 1-based push of the run that first raised the alarm, -1 if none
};

struct RecordedSuggestions {
  std::vector<CandidateEvidence> candidates;  ///< per push and candidate, file order
  std::vector<RunSuggestion> runs;            ///< per run, in (participant, run) order
  /// Every push's efficiency ρ (pushEfficiency) for every feature, known and candidate, with
  /// what the person corrected: fitChanceEfficiency's samples. A feature whose u* did not
  /// converge in a push is left out for it.
  std::vector<EfficiencySample> efficiencies;
};

/// Runs the misspecification monitor over every recorded run: candidates are the task's
/// learnable features that the record's robot did not know, estimated with the same
/// estimator options as `rows` (scoreRecordedPushes of the same data, task and config); the
/// known features' posteriors are the rows' sequential ones. The chance efficiencies are the
/// relevance model's, or with `hold_out_participant` fitted for each participant on the other
/// participants' pushes (fitChanceEfficiency): what a model fitted without that person would
/// name, the estimate for people the model has not seen.
RecordedSuggestions suggestForRecordedRuns(const RecordedPushFile& data, const Task& task, const InferenceConfig& config,
                                           const std::vector<ScoredFeature>& rows, const MisspecificationOptions& options,
                                           bool hold_out_participant = false);

}  // namespace phri
