#pragma once
/// @file
/// Maximum-likelihood χ² fits of P(β̂ | r) per feature, and per hypothesis-space size K where
/// there are enough samples (RelevanceModel::by_k), from labelled β̂ samples.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <phri/inference/relevance_model.hpp>

namespace phri {

struct RelevanceSample {
  std::string feature;
  bool relevant = false;
  double beta = 0.0;  ///< > 0
  int k = 0;          ///< hypothesis-space size K; 0 when unknown (pooled fit only)
};

struct RelevanceFitOptions {
  BetaVariant variant = BetaVariant::kAuthors;
  /// A (feature, K) gets its own fits only with at least this many samples of each r;
  /// otherwise that K uses the feature's pooled fit.
  int min_samples_per_k = 20;
  std::string source;  ///< recorded in the model's fitted_on
};

struct RelevanceFitResult {
  RelevanceModel model;
  /// Per feature: {relevant: {df, scale, log_likelihood, ks_statistic, samples}, irrelevant: ...
  /// (the pooled fits), "k": {"1": {relevant, irrelevant}, ...}, "k_pooled": [K values that fell
  /// back to the pooled fits]}.
  nlohmann::json report;
};

/// Throws InputError naming `options.source` when a feature lacks 2 samples of either r, or a
/// sample is not positive.
RelevanceFitResult fitRelevance(const std::vector<RelevanceSample>& samples, const RelevanceFitOptions& options);

/// One push's efficiency ρ_f = ‖u*_f‖² / ‖u_H‖² for one feature f, known or candidate.
struct EfficiencySample {
  int push = 0;           ///< which push, for the reader (not used by the fit)
  std::string feature;
  std::string corrected;  ///< what the person was correcting in that push ("accident" for a bump)
  double rho = 0.0;       ///< in [0, 1]
};

/// ChanceEfficiency::rates: per feature, the mean ρ of the pushes that corrected another
/// feature and changed this one. Left out: accidents (a bump is about nothing, and large bumps
/// align with every feature more than corrections do), and pushes with ρ = 0 (the feature did
/// not change: a feature with a small support, as the laptop's, would otherwise get a chance
/// near 0 and be named for any push that reaches it). Throws InputError naming `source` for a
/// ρ outside [0, 1], and for a feature with fewer than `min_samples` such pushes unless
/// `skip_sparse` (then that feature has no rate and ChanceEfficiency::of falls back), and for
/// no samples at all.
std::map<std::string, double> fitChanceEfficiency(const std::vector<EfficiencySample>& samples, const std::string& source,
                                                  int min_samples = 20, bool skip_sparse = false);

/// RelevanceModel::rivals: per feature f, maximum-likelihood normals of the rival strength
/// (RelevanceModel::rivalStrength with `model`'s chance efficiencies) of the pushes about f
/// (r = 1) and of every other push, accidents included (r = 0), each push's strength over the
/// other features that `samples` holds for it. Only features with at least `min_samples` pushes
/// of each r get a fit. Throws InputError naming `source` for a ρ outside [0, 1].
std::map<std::string, RivalRelevance> fitRivalStrength(const std::vector<EfficiencySample>& samples,
                                                       const RelevanceModel& model, const std::string& source,
                                                       int min_samples = 20);

}  // namespace phri
