#pragma once
/// @file
/// The two-sample Kolmogorov–Smirnov test.

#include <vector>

namespace phri {

struct KsResult {
  double statistic = 0.0;  ///< D = sup |F₁(x) − F₂(x)|
  double p_value = 1.0;    ///< asymptotic (Kolmogorov distribution, Stephens' small-sample correction)
};

/// D and its p-value for samples `a` and `b` (each non-empty; NaNs are not allowed).
/// p uses λ = (√nₑ + 0.12 + 0.11/√nₑ)·D, nₑ = nm/(n+m), Q(λ) = 2Σ(−1)^(k−1)e^(−2k²λ²)
/// (Press et al., Numerical Recipes, 14.3), as scipy's ks_2samp 'asymp' mode up to the correction.
KsResult twoSampleKs(std::vector<double> a, std::vector<double> b);

/// The same with weights on `b` (non-negative, not all zero; the ECDF of b is weighted), m in
/// the p-value replaced by the effective sample size (Σw)²/Σw² (Kish).
KsResult twoSampleKs(std::vector<double> a, const std::vector<double>& b, const std::vector<double>& weights);

}  // namespace phri
