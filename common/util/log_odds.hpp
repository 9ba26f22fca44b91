#pragma once
/// @file
/// Probabilities and log-odds, one definition for the relevance model, the relevance filter,
/// the simulated person's efficiency and its calibration.

#include <cmath>

namespace phri {

/// The logistic function 1/(1 + e^{−x}), without overflow for any finite x.
inline double logistic(double log_odds) {
  if (log_odds >= 0.0) return 1.0 / (1.0 + std::exp(-log_odds));
  const double e = std::exp(log_odds);
  return e / (1.0 + e);
}

/// log(p/(1 − p)) for p in (0, 1).
inline double logit(double p) { return std::log(p) - std::log1p(-p); }

}  // namespace phri
