#pragma once
/// @file
/// Maximum-likelihood χ² fits of P(β̂ | r) per feature, and per hypothesis-space size K where
/// there are enough samples (RelevanceModel::by_k), from labelled β̂ samples.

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

}  // namespace phri
