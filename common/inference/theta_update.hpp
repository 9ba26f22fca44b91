#pragma once
/// @file
/// Objective-weight updates from one correction, per learned feature i:
///  - fixed (Bajcsy et al. 2017; eq. 14):   θ'_i = θ_i − α_i ΔΦ_i
///  - adaptive (Bobu et al. 2018, eq. 13): θ'_i = θ_i − α_i w_i(θ'_i) ΔΦ_i with
///      w_i(x) = P1 e^{−x ΔΦ_i} / (P1 e^{−x ΔΦ_i} + P0 (λ_i/π)^{1/2} e^{−λ_i ΔΦ_i²}),
///    P1 = P(r=1 | β̂_i) = 1 − P0, i.e. the MAP of the paper's posterior with k = 1 per feature.
/// Both then clip θ'_i to [−cap_i, cap_i]. Efficiency is never learned.

#include <string>

#include <phri/messages/theta.hpp>
#include <phri/util/schema.hpp>

namespace phri {

struct LearningGains {
  double alpha = 1.0;       ///< step size α_i (the prior's variance)
  double cap = 1.0;         ///< |θ_i| <= cap
  double lambda = 3.14159;  ///< λ_i of the r = 0 Gaussian on ΔΦ

  /// One feature's entry under the inference config's `learning: gains:` (util/schema.hpp).
  template <class V>
  void visit(V& v) {
    using namespace schema;
    v("alpha", alpha, required() & positive());
    v("cap", cap, required() & positive());
    v("lambda", lambda, required() & positive());
  }
};

struct ThetaStep {
  double theta = 0.0;      ///< θ'_i after clipping
  double weight = 1.0;     ///< w_i(θ'_i) before clipping (1 for the fixed method)
  double residual = 0.0;   ///< |f(θ')| of the MAP equation before clipping
  int iterations = 0;
  bool converged = true;   ///< false: θ is unchanged and the failure must be reported
};

/// eq. 14 for one feature.
ThetaStep fixedUpdate(double theta, double delta_phi, const LearningGains& gains);

/// eq. 13 for one feature: solves f(x) = x − θ + α w(x) ΔΦ = 0 by Newton's method
/// with the exact derivative f'(x) = 1 − α ΔΦ² w(1 − w), safeguarded by bisection inside the
/// bracket [θ − αΔΦ, θ] (f changes sign there), to |f| <= 1e-12·max(1, |θ|).
ThetaStep adaptiveUpdate(double theta, double delta_phi, double p_relevant, const LearningGains& gains);

}  // namespace phri
