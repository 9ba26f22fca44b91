#pragma once
/// @file
/// P(r | β̂) per feature from χ² likelihoods P(β̂ | r) and a prior P(r) (Bobu et al. 2018,
/// "Estimating θ": P(r | β̂) ∝ P(β̂ | r) P(r)), optionally fitted per hypothesis-space size K.
///
/// Why per K: the authors' β̂ = K‖u*‖²/(2|‖u_H‖² − ‖u*‖²|) carries the factor K, so the same
/// push scores K times higher for a robot that knows K features. Fits pooled over K = 1, 2, 3
/// put a one-feature robot's relevant pushes in the low tail of the r = 1 fit. A model may hold
/// fits per (feature, K); a K without its own fit (too few samples when fitted) uses the
/// feature's pooled fit.

#include <map>
#include <optional>
#include <string>

#include <phri/inference/beta.hpp>
#include <phri/inference/chi_squared.hpp>

namespace phri {

struct FeatureRelevance {
  ChiSquared relevant;    ///< P(β̂ | r = 1)
  ChiSquared irrelevant;  ///< P(β̂ | r = 0)
};

/// Per feature f, the mean push efficiency ρ_f = ‖u*_f‖² / ‖u_H‖² of the pushes that were about
/// another feature and changed f: how much of a push f explains by chance, because its gradient
/// lies along the directions people push in anyway (fitChanceEfficiency). The
/// misspecification monitor names the candidate whose ρ is the most above its chance
/// (docs/misspecification.md).
struct ChanceEfficiency {
  std::map<std::string, double> rates;  ///< each in (0, 1]
  /// The rate of `feature`; for a feature without one the largest rate (no feature is favoured
  /// for lack of data), and 1 when there are none (ρ is then compared as it is).
  double of(const std::string& feature) const;
};

class RelevanceModel {
 public:
  /// Loads a model file:
  ///   variant: authors           # the β̂ variant the fits were made with
  ///   prior_relevant: 0.5        # P(r = 1); 0.5 is the paper's uniform prior
  ///   features: {table: {relevant: {df, scale}, irrelevant: {df, scale}}, ...}
  ///   default: {relevant: {...}, irrelevant: {...}}   # optional, for features not listed
  ///   by_k: {table: {1: {relevant: {...}, irrelevant: {...}}, 2: ...}, ...}  # optional, per K
  ///   chance_efficiency: {table: 0.14, ...}  # optional, see chance_efficiency below
  ///   fitted_on: {...}           # optional provenance (samples, counts), kept verbatim
  /// Files without by_k (older ones) load as pooled fits.
  static RelevanceModel load(const std::string& path);
  /// Writes the same format (atomically); `comment` goes on top as provenance.
  void save(const std::string& path, const std::string& comment) const;

  BetaVariant variant = BetaVariant::kAuthors;
  double prior_relevant = 0.5;
  /// Hold P(r = 1 | β̂) at its peak beyond the peak of the likelihood ratio (YAML key
  /// `monotone_in_beta`, default true). With loc 0 the log-likelihood ratio of two χ² fits is
  /// a·log β̂ + b·β̂ + c; when the irrelevant fit has the longer tail (b < 0 < a) it peaks at
  /// β̂* = a/|b| and then falls, so a near-perfectly efficient push would count as irrelevant.
  /// That contradicts the model's premise (efficient pushes are relevant, Bobu et al. §3) and
  /// comes from a few large irrelevant samples; on the authors' real pilot pushes every fitted
  /// feature has this shape. The mirror case (a < 0 < b: the relevant fit has the smaller df,
  /// so the ratio rises again towards β̂ = 0, as in the pilot's cup fit for K = 2) is held at
  /// its trough β̂* = −a/b: an inefficient push is never evidence of relevance either.
  bool monotone_in_beta = true;
  std::map<std::string, FeatureRelevance> features;
  std::optional<FeatureRelevance> fallback;
  /// Fits per feature and hypothesis-space size K, used instead of the pooled one for that K.
  std::map<std::string, std::map<int, FeatureRelevance>> by_k;
  /// Fitted on the same people as the χ² fits.
  ChanceEfficiency chance_efficiency;
  /// What the fits were made from, as a one-line YAML flow mapping ("" when unknown).
  std::string fitted_on;

  /// The model of `feature` for a robot knowing `k` features: the per-K fit if there is one,
  /// else the feature's pooled fit, else the default (k <= 0: pooled). Throws InputError naming
  /// the feature if none.
  const FeatureRelevance& of(const std::string& feature, int k = 0) const;
  /// log P(β̂ | r = 1) − log P(β̂ | r = 0) for `feature` (with the monotone hold below): finite
  /// for every β̂ >= 0 including 0 and +∞. Throws InputError for NaN or negative β̂.
  double logLikelihoodRatio(const std::string& feature, double beta, int k = 0) const;
  /// P(r = 1 | β̂) = σ(logLikelihoodRatio + logit(prior_relevant)): in [0, 1] for every
  /// β̂ >= 0 including 0 and +∞. Throws InputError for NaN or negative β̂.
  double probabilityRelevant(const std::string& feature, double beta, int k = 0) const;
};

}  // namespace phri
