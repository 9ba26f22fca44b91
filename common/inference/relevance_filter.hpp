#pragma once
/// @file
/// Sequential relevance: P(r_i = 1 | β̂_i,1 .. β̂_i,t) over the pushes of one task, per known
/// feature i, by forward filtering a two-state hidden Markov model.
///
/// Bobu et al. (2018) judge every push alone: the P(r | β̂) ∝ P(β̂ | r) P(r) of "Estimating θ"
/// with the uniform P(r) feeds eq. 13 as P1 = P(r = 1 | β̂_t). People who correct a
/// feature keep correcting it for the rest of the task, so here r is a hidden state that
///  - starts a task at P(r = 1) = `prior`,
///  - between consecutive pushes switches (r → 1 − r) with probability `switch_probability`,
///  - emits each push's β̂ with the relevance model's likelihoods P(β̂ | r).
/// The posterior after push t, P(r = 1 | β̂_1..β̂_t), replaces the per-push P(r = 1 | β̂_t) in
/// eq. 13 when the learner's relevance mode is `sequential`. With switch_probability
/// 0.5 the past carries no information and the posterior equals the per-push P (for prior
/// 0.5); with 0 it is the prior odds times the product of the pushes' likelihood ratios.
///
/// The state is kept as log-odds clamped to ±kMaxLogOdds, so P stays strictly inside (0, 1)
/// whatever β̂ was (0, 1e-300, 1e6, ∞ all give finite likelihood ratios, see ChiSquared::logPdf).

#include <map>
#include <string>

#include <phri/messages/theta.hpp>
#include <phri/util/log_odds.hpp>
#include <phri/util/schema.hpp>

namespace phri {


struct RelevanceFilterOptions {
  RelevanceMode mode = RelevanceMode::kPerPush;  ///< which P drives θ̂ (the filter runs either way)
  double prior = 0.5;               ///< P(r = 1) at the start of a task, in (0, 1)
  double switch_probability = 0.05; ///< P(r_t ≠ r_{t−1}) between consecutive pushes, in [0, 0.5]
  /// Throws InputError naming `where` and the option when out of range.
  void validate(const std::string& where) const;

  /// The keys of the inference config's `relevance:` section (util/schema.hpp), with the
  /// ranges validate() checks.
  template <class V>
  void visit(V& v) {
    using namespace schema;
    v.parsed("mode", mode, parseRelevanceMode);
    v("prior", prior, above(0.0) & below(1.0));
    v("switch_probability", switch_probability, nonNegative() & atMost(0.5));
  }
};

class RelevanceFilter {
 public:
  /// |log-odds| bound: P ∈ [σ(−30), σ(30)] = [9.4e-14, 1 − 9.4e-14].
  static constexpr double kMaxLogOdds = 30.0;

  /// Throws InputError if the options are out of range.
  explicit RelevanceFilter(RelevanceFilterOptions options = {});

  /// A new task: every feature back to the prior, no pushes seen.
  void reset();
  /// One converged push's evidence for `feature`: log P(β̂ | r = 1) − log P(β̂ | r = 0)
  /// (RelevanceModel::logLikelihoodRatio). Predicts through the switch (except on the task's
  /// first push of the feature), then updates. Returns P(r = 1 | β̂_1..β̂_t). Throws InputError
  /// for a NaN ratio (±∞ are clamped). Pushes that did not converge must not be passed: they
  /// leave the posterior unchanged.
  double update(const std::string& feature, double log_likelihood_ratio);

  /// An observation of r itself rather than of a β̂: someone who knows (an operator accepting
  /// a suggested feature) says the task's pushes so far were (`relevant`) or were not about
  /// `feature`. The posterior becomes 1 or 0 (to the log-odds bound), and the next push predicts
  /// through the switch from there: P(r = 1) = 1 − s or s before its β̂ is weighed.
  void confirm(const std::string& feature, bool relevant);
  /// P(r = 1 | the task's pushes so far); the prior for a feature not yet pushed on.
  double posterior(const std::string& feature) const;
  /// The state per feature pushed on in this task (log-odds of the posterior), for persistence.
  const std::map<std::string, double>& logOdds() const { return log_odds_; }
  /// Restores a saved state; throws InputError naming `where` for a non-finite value.
  void restore(const std::map<std::string, double>& log_odds, const std::string& where);
  const RelevanceFilterOptions& options() const { return options_; }

 private:
  RelevanceFilterOptions options_;
  double prior_log_odds_;
  std::map<std::string, double> log_odds_;
};

}  // namespace phri
