#include <phri/inference/theta_update.hpp>

#include <algorithm>
#include <cmath>

#include <phri/util/error.hpp>

namespace phri {

namespace {
double clip(double theta, double cap) { return std::clamp(theta, -cap, cap); }
}  // namespace

ThetaStep fixedUpdate(double theta, double delta_phi, const LearningGains& gains) {
  ThetaStep step;
  step.theta = clip(theta - gains.alpha * delta_phi, gains.cap);
  return step;
}

ThetaStep adaptiveUpdate(double theta, double delta_phi, double p_relevant, const LearningGains& gains) {
  ThetaStep step;
  step.theta = clip(theta, gains.cap);
  if (delta_phi == 0.0 || p_relevant <= 0.0) {
    step.weight = 0.0;
    return step;
  }
  if (p_relevant >= 1.0) {
    step = fixedUpdate(theta, delta_phi, gains);
    return step;
  }
  // w(x) = 1 / (1 + e^{log_b + x ΔΦ}), log_b = log(P0/P1) + ½ log(λ/π) − λ ΔΦ².
  const double log_b = std::log1p(-p_relevant) - std::log(p_relevant) + 0.5 * std::log(gains.lambda / M_PI) -
                       gains.lambda * delta_phi * delta_phi;
  const auto weight = [&](double x) {
    const double z = log_b + x * delta_phi;
    return z > 0.0 ? std::exp(-z) / (1.0 + std::exp(-z)) : 1.0 / (1.0 + std::exp(z));
  };
  const auto f = [&](double x) { return x - theta + gains.alpha * weight(x) * delta_phi; };
  // f(θ) = αwΔΦ and f(θ − αΔΦ) = −αΔΦ(1 − w) have opposite signs.
  double lo = std::min(theta, theta - gains.alpha * delta_phi);
  double hi = std::max(theta, theta - gains.alpha * delta_phi);
  const double tolerance = 1e-12 * std::max(1.0, std::abs(theta));
  double x = theta - gains.alpha * p_relevant * delta_phi;  // the update with w = P1
  step.converged = false;
  for (int it = 0; it < 100; ++it) {
    step.iterations = it + 1;
    const double fx = f(x);
    if (std::abs(fx) <= tolerance) {
      step.converged = true;
      break;
    }
    if ((fx > 0.0) == (f(hi) > 0.0)) hi = x; else lo = x;
    const double w = weight(x);
    const double derivative = 1.0 - gains.alpha * delta_phi * delta_phi * w * (1.0 - w);
    double next = derivative != 0.0 ? x - fx / derivative : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // Newton left the bracket: bisect
    x = next;
  }
  step.residual = std::abs(f(x));
  if (!step.converged) {
    step.theta = clip(theta, gains.cap);
    return step;
  }
  step.weight = weight(x);
  step.theta = clip(x, gains.cap);
  return step;
}

}  // namespace phri
