#include <phri/evaluation/ks_test.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

#include <phri/util/error.hpp>

namespace phri {
namespace {

void checkSample(const std::vector<double>& v) {
  if (v.empty()) throw InputError("KS test", "both samples must be non-empty");
  if (std::any_of(v.begin(), v.end(), [](double x) { return std::isnan(x); })) throw InputError("KS test", "a sample holds NaN");
}

// Q_KS(λ) = 2 Σ (−1)^(k−1) exp(−2k²λ²), the Kolmogorov distribution's survival function.
double kolmogorovSurvival(double lambda) {
  if (lambda < 1e-3) return 1.0;  // the series does not converge there; p is 1
  double q = 0.0, sign = 1.0;
  for (int k = 1; k <= 100; ++k) {
    const double term = sign * std::exp(-2.0 * k * k * lambda * lambda);
    q += term;
    if (std::abs(term) < 1e-12 * std::abs(q)) break;
    sign = -sign;
  }
  return std::clamp(2.0 * q, 0.0, 1.0);
}

}  // namespace

KsResult twoSampleKs(std::vector<double> a, const std::vector<double>& b, const std::vector<double>& weights) {
  checkSample(a);
  checkSample(b);
  if (weights.size() != b.size() || std::any_of(weights.begin(), weights.end(), [](double w) { return !(w >= 0.0) || !std::isfinite(w); })) {
    throw InputError("KS test", "weights must be one finite non-negative number per value");
  }
  const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
  if (!(total > 0.0)) throw InputError("KS test", "weights are all zero");
  std::sort(a.begin(), a.end());
  std::vector<size_t> order(b.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t x, size_t y) { return b[x] < b[y]; });
  const double n = static_cast<double>(a.size());
  size_t i = 0, j = 0;
  double fb = 0.0, d = 0.0;
  while (i < a.size() && j < order.size()) {
    const double x = std::min(a[i], b[order[j]]);
    while (i < a.size() && a[i] <= x) ++i;  // ties move both ECDFs together
    while (j < order.size() && b[order[j]] <= x) fb += weights[order[j++]] / total;
    d = std::max(d, std::abs(i / n - fb));
  }
  double sum_w2 = 0.0;
  for (double w : weights) sum_w2 += (w / total) * (w / total);
  const double m = 1.0 / sum_w2;  // effective sample size; = b.size() for equal weights
  const double ne = std::sqrt(n * m / (n + m));
  return {d, kolmogorovSurvival((ne + 0.12 + 0.11 / ne) * d)};
}

KsResult twoSampleKs(std::vector<double> a, std::vector<double> b) {
  const std::vector<double> ones(b.size(), 1.0);
  if (b.empty()) checkSample(b);
  return twoSampleKs(std::move(a), b, ones);
}

}  // namespace phri
