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
#include <utility>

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

/// A normal distribution N(mean, sd²), for the rival strength below.
struct Normal {
  double mean = 0.0;
  double sd = 1.0;  ///< > 0
  double logPdf(double x) const;
  /// The narrowest rival-strength fit (fitRivalStrength, and what a model file may hold): a
  /// 5 % spread in the rival's ratio to its chance. Pushes that agree more closely are a sample
  /// too small to say so, and rivalLogLikelihoodRatio's grid resolves this width.
  static constexpr double kSmallestRivalSd = 0.05;
};

/// P(s | r) for one feature f, where s is the rival strength of a push: how well the best other
/// feature of the task explains it, against that feature's chance (RelevanceModel::rivalStrength).
struct RivalRelevance {
  Normal relevant;    ///< P(s | r = 1)
  Normal irrelevant;  ///< P(s | r = 0)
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
  ///   rival_strength: {table: {relevant: {mean, sd}, irrelevant: {mean, sd}}, ...}  # optional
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
  /// P(s | r) of the rival strength per feature (YAML `rival_strength`; fitRivalStrength). A
  /// feature without a fit takes no evidence from its rivals.
  std::map<std::string, RivalRelevance> rivals;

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
  /// σ(log_likelihood_ratio + logit(prior_relevant)): P(r = 1) from a push's whole evidence
  /// (logLikelihoodRatio plus rivalEvidence, say).
  double probabilityRelevantGiven(double log_likelihood_ratio) const;

  /// Rival evidence, phri's step beyond the paper's P(r | β̂). The paper judges a push against
  /// each feature alone; a push that another feature of the task explains much better than it
  /// would by chance is less likely to be about this one. On the authors' real pilot pushes
  /// the strength alone separates relevant from irrelevant pushes with ROC AUC 0.69 (table),
  /// 0.85 (cup) and 0.96 (human), where β̂ gives 0.84, 0.95 and 0.82 (docs/relevance.md).
  ///
  /// The rival strength of `feature` in one push: ln max over the other features g of
  /// max(ρ_g, kRivalFloor) / c_g, with ρ_g = ‖u*_g‖² / ‖u_H‖² the push's efficiency for g
  /// (`efficiencies`: every feature of the task with a converged u*, known or candidate) and c_g
  /// its chance (chance_efficiency). nullopt when `efficiencies` holds no other feature.
  std::optional<double> rivalStrength(const std::string& feature, const std::map<std::string, double>& efficiencies) const;
  static constexpr double kRivalFloor = 1e-3;  ///< a feature the push does not change still has a finite strength
  /// ln(max(ρ, kRivalFloor) / c): how much more of a push `feature` explains than it would by chance.
  double strengthAgainstChance(const std::string& feature, double rho) const;
  /// log P(s | r = 1) − log P(s | r = 0) for `feature`, where each P(s | r) is its normal mixed
  /// with a uniform density over the strengths possible (rivalStrengthRange) in the share
  /// rival_outlier_share: a normal's thin tails would give one push far from both fits an
  /// unbounded ratio (the pilot's cup fits alone give more than 20 in log-odds to a push that no
  /// feature explains). The ratio is held non-increasing in s, as monotone_in_beta holds β̂'s: a
  /// stronger rival is never evidence of relevance. Below its largest value (on a grid of at least 256 steps over the
  /// range, four per narrowest sd) it holds that value, and above it the smallest value met so
  /// far, so a tail where the wider normal wins again does not count. 0 for a feature without a
  /// fit. Throws InputError for a strength that is not finite.
  double rivalLogLikelihoodRatio(const std::string& feature, double strength) const;
  /// What the push's rivals say of `feature` (`efficiencies` as for rivalStrength, `feature`'s
  /// own among them): rivalLogLikelihoodRatio, except that evidence *for* relevance counts only
  /// when the feature explains more of the push than its chance, and at least as much as its
  /// best rival, each against its chance. A push that no feature of the library explains has only weak rivals, and that
  /// must not make it look relevant to every feature: it is the push of a person who corrects
  /// something the robot cannot represent. On the pilot (each participant judged by fits to the
  /// others) this rule also predicts better than the ratio alone: mean log loss 0.445 against
  /// 0.482 per push, ROC AUC 0.922 against 0.913. 0 without a fit, a rival or the feature's ρ.
  double rivalEvidence(const std::string& feature, const std::map<std::string, double>& efficiencies) const;
  /// [ln(kRivalFloor / largest chance), ln(1 / smallest chance)]: every strength a push can have.
  std::pair<double, double> rivalStrengthRange() const;
  /// The share of pushes whose rival strength is taken as unlike either fit (YAML
  /// `rival_outlier_share`, in [0, 1)). On the authors' pilot pushes, each participant judged
  /// by fits to the other eleven, the mean log loss per push is flat from 0.1 to 0.3 (0.445,
  /// 0.443, 0.445) and worse below (0.449 at 0.05, 0.478 with the normals alone; 0.534 without
  /// rival evidence): docs/relevance.md.
  double rival_outlier_share = 0.1;
  bool usesRivals() const { return !rivals.empty(); }
};

}  // namespace phri
