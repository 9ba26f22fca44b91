#pragma once
/// @file
/// P(r | β̂) per feature from χ² likelihoods P(β̂ | r) and a prior P(r) (Bobu et al. 2018,
/// "Estimating θ": P(r | β̂) ∝ P(β̂ | r) P(r)).

#include <map>
#include <optional>
#include <string>

#include "inference/beta.hpp"
#include "inference/chi_squared.hpp"

namespace phri {

struct FeatureRelevance {
  ChiSquared relevant;    ///< P(β̂ | r = 1)
  ChiSquared irrelevant;  ///< P(β̂ | r = 0)
};

class RelevanceModel {
 public:
  /// Loads a model file:
  ///   variant: authors           # the β̂ variant the fits were made with
  ///   prior_relevant: 0.5        # P(r = 1); 0.5 is the paper's uniform prior
  ///   features: {table: {relevant: {df, scale}, irrelevant: {df, scale}}, ...}
  ///   default: {relevant: {...}, irrelevant: {...}}   # optional, for features not listed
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
  /// feature has this shape.
  bool monotone_in_beta = true;
  std::map<std::string, FeatureRelevance> features;
  std::optional<FeatureRelevance> fallback;

  /// The model of `feature` (or the default); throws InputError naming the feature if none.
  const FeatureRelevance& of(const std::string& feature) const;
  /// P(r = 1 | β̂) for `feature`, computed in log space: finite and in [0, 1] for every
  /// β̂ >= 0 including 0 and +∞. Throws InputError for NaN or negative β̂.
  double probabilityRelevant(const std::string& feature, double beta) const;
};

}  // namespace phri
