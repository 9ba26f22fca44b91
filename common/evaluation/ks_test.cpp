#include "evaluation/ks_test.hpp"

#include <algorithm>
#include <cmath>

#include "util/error.hpp"

namespace phri {

KsResult twoSampleKs(std::vector<double> a, std::vector<double> b) {
  if (a.empty() || b.empty()) throw InputError("KS test", "both samples must be non-empty");
  for (const auto* v : {&a, &b}) {
    if (std::any_of(v->begin(), v->end(), [](double x) { return std::isnan(x); })) throw InputError("KS test", "a sample holds NaN");
  }
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  const double n = static_cast<double>(a.size()), m = static_cast<double>(b.size());
  size_t i = 0, j = 0;
  double d = 0.0;
  while (i < a.size() && j < b.size()) {
    const double x = std::min(a[i], b[j]);
    while (i < a.size() && a[i] <= x) ++i;  // ties move both ECDFs together
    while (j < b.size() && b[j] <= x) ++j;
    d = std::max(d, std::abs(i / n - j / m));
  }
  KsResult result;
  result.statistic = d;
  const double ne = std::sqrt(n * m / (n + m));
  const double lambda = (ne + 0.12 + 0.11 / ne) * d;
  if (lambda < 1e-3) return result;  // the series does not converge there; p is 1
  double q = 0.0, sign = 1.0;
  for (int k = 1; k <= 100; ++k) {
    const double term = sign * std::exp(-2.0 * k * k * lambda * lambda);
    q += term;
    if (std::abs(term) < 1e-12 * std::abs(q)) break;
    sign = -sign;
  }
  result.p_value = std::clamp(2.0 * q, 0.0, 1.0);
  return result;
}

}  // namespace phri
