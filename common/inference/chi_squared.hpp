#pragma once
/// @file
/// The scaled χ² distribution (loc 0) used for P(β̂ | r) (Bobu et al. 2018, §3 and Fig. 3):
/// x/scale ~ χ²(df). Density, CDF, maximum-likelihood fit and a Kolmogorov–Smirnov statistic.

#include <vector>

namespace phri {

struct ChiSquared {
  double df = 1.0;     ///< degrees of freedom, > 0
  double scale = 1.0;  ///< > 0

  /// log density at x >= 0. x = 0 is evaluated at the smallest positive double, so the result
  /// is finite for every df (the density itself is infinite there when df < 2).
  double logPdf(double x) const;
  /// P(X <= x), the regularised lower incomplete gamma function P(df/2, x/(2·scale)).
  double cdf(double x) const;
};

struct ChiSquaredFit {
  ChiSquared distribution;
  double log_likelihood = 0.0;
  double ks_statistic = 0.0;  ///< sup |F_empirical − F_fitted|
  int samples = 0;
};

/// Maximum-likelihood (df, scale) with loc fixed at 0 for positive samples. For fixed df the
/// likelihood is maximised by scale = mean/df, so only df is searched (golden section on
/// log df). Throws std::invalid_argument for fewer than 2 samples or a non-positive one.
ChiSquaredFit fitChiSquared(const std::vector<double>& samples);

/// The regularised lower incomplete gamma function P(a, x) (series or continued fraction,
/// as in Press et al., Numerical Recipes, 3rd ed., §6.2).
double regularizedLowerGamma(double a, double x);

}  // namespace phri
