#include <phri/inference/relevance_filter.hpp>

#include <algorithm>
#include <cmath>

#include <phri/util/error.hpp>

namespace phri {

void RelevanceFilterOptions::validate(const std::string& where) const { schema::check(*this, where); }

RelevanceFilter::RelevanceFilter(RelevanceFilterOptions options) : options_(options) {
  options_.validate("relevance filter");
  prior_log_odds_ = std::clamp(logit(options_.prior), -kMaxLogOdds, kMaxLogOdds);
}

void RelevanceFilter::reset() { log_odds_.clear(); }

double RelevanceFilter::update(const std::string& feature, double log_likelihood_ratio) {
  if (std::isnan(log_likelihood_ratio)) {
    throw InputError("log-likelihood ratio of feature '" + feature + "'", "is NaN");
  }
  double predicted = prior_log_odds_;
  const auto it = log_odds_.find(feature);
  if (it != log_odds_.end()) {
    // P(r_t = 1) = (1 − s) P + s (1 − P); in odds, with x = e^{−L} (|L| <= 30, no overflow):
    // (1 − s + s x) / ((1 − s) x + s).
    const double s = options_.switch_probability;
    const double x = std::exp(-it->second);
    predicted = s == 0.0 ? it->second : std::log((1.0 - s) + s * x) - std::log((1.0 - s) * x + s);
  }
  const double llr = std::clamp(log_likelihood_ratio, -2.0 * kMaxLogOdds, 2.0 * kMaxLogOdds);
  const double updated = std::clamp(predicted + llr, -kMaxLogOdds, kMaxLogOdds);
  log_odds_[feature] = updated;
  return logistic(updated);
}

void RelevanceFilter::confirm(const std::string& feature, bool relevant) {
  log_odds_[feature] = relevant ? kMaxLogOdds : -kMaxLogOdds;
}

double RelevanceFilter::posterior(const std::string& feature) const {
  const auto it = log_odds_.find(feature);
  return logistic(it == log_odds_.end() ? prior_log_odds_ : it->second);
}

void RelevanceFilter::restore(const std::map<std::string, double>& log_odds, const std::string& where) {
  for (const auto& [feature, value] : log_odds) {
    if (!std::isfinite(value)) throw InputError(where, "relevance log-odds of feature '" + feature + "' is not finite");
  }
  log_odds_.clear();
  for (const auto& [feature, value] : log_odds) log_odds_[feature] = std::clamp(value, -kMaxLogOdds, kMaxLogOdds);
}

}  // namespace phri
