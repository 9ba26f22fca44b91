#include <phri/inference/chi_squared.hpp>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace phri {

double ChiSquared::logPdf(double x) const {
  const double y = std::clamp(x / scale, DBL_MIN, 1e300);  // finite log terms at 0 and ∞
  const double k = df / 2.0;
  return (k - 1.0) * std::log(y) - y / 2.0 - k * std::log(2.0) - std::lgamma(k) - std::log(scale);
}

double ChiSquared::cdf(double x) const {
  if (!(x > 0.0)) return 0.0;
  return regularizedLowerGamma(df / 2.0, x / (2.0 * scale));
}

double regularizedLowerGamma(double a, double x) {
  if (x <= 0.0) return 0.0;
  if (std::isinf(x)) return 1.0;
  const double log_prefactor = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    // Series: P = e^{−x} x^a / Γ(a+1) Σ x^n / ((a+1)…(a+n)).
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 10000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-16) break;
    }
    return std::min(1.0, sum * std::exp(log_prefactor));
  }
  // Continued fraction for Q = 1 − P (modified Lentz).
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 10000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return std::max(0.0, 1.0 - std::exp(log_prefactor) * h);
}

ChiSquaredFit fitChiSquared(const std::vector<double>& samples) {
  if (samples.size() < 2) throw std::invalid_argument("a χ² fit needs at least 2 samples");
  double sum = 0.0, sum_log = 0.0;
  for (double x : samples) {
    if (!(x > 0.0) || !std::isfinite(x)) throw std::invalid_argument("χ² fit samples must be positive and finite");
    sum += x;
    sum_log += std::log(x);
  }
  const double n = static_cast<double>(samples.size());
  const double mean = sum / n;
  // Profile log-likelihood in df, with scale = mean/df.
  const auto profile = [&](double log_df) {
    const double df = std::exp(log_df), k = df / 2.0, scale = mean / df;
    return (k - 1.0) * (sum_log - n * std::log(scale)) - sum / (2.0 * scale) - n * k * std::log(2.0) -
           n * std::lgamma(k) - n * std::log(scale);
  };
  double lo = std::log(1e-3), hi = std::log(1e4);
  const double golden = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = hi - golden * (hi - lo), b = lo + golden * (hi - lo);
  double fa = profile(a), fb = profile(b);
  while (hi - lo > 1e-12) {
    if (fa > fb) {
      hi = b; b = a; fb = fa;
      a = hi - golden * (hi - lo);
      fa = profile(a);
    } else {
      lo = a; a = b; fa = fb;
      b = lo + golden * (hi - lo);
      fb = profile(b);
    }
  }
  ChiSquaredFit fit;
  fit.distribution.df = std::exp(0.5 * (lo + hi));
  fit.distribution.scale = mean / fit.distribution.df;
  fit.samples = static_cast<int>(samples.size());
  fit.log_likelihood = 0.0;
  for (double x : samples) fit.log_likelihood += fit.distribution.logPdf(x);
  std::vector<double> sorted = samples;
  std::sort(sorted.begin(), sorted.end());
  for (size_t i = 0; i < sorted.size(); ++i) {
    const double f = fit.distribution.cdf(sorted[i]);
    fit.ks_statistic = std::max({fit.ks_statistic, (i + 1) / n - f, f - i / n});
  }
  return fit;
}

}  // namespace phri
