#include "inference/optimal_correction.hpp"

#include <cmath>

namespace phri {

const char* toString(CorrectionStatus status) {
  switch (status) {
    case CorrectionStatus::kConverged: return "converged";
    case CorrectionStatus::kNoFeatureChange: return "no_feature_change";
    case CorrectionStatus::kNoPush: return "no_push";
    case CorrectionStatus::kNotConverged: return "not_converged";
    case CorrectionStatus::kUnreachable: return "unreachable";
  }
  return "unknown";
}

void measureOptimality(WindowedFeature& feature, double target, CorrectionResult& result) {
  Eigen::VectorXd g;
  const double c = feature.value(result.u, g) - target;
  ++result.evaluations;
  result.constraint_residual = std::abs(c);
  const double g2 = g.squaredNorm();
  // λ minimising ‖2u + λg‖: the stationarity residual is twice u's component normal to g.
  const double lambda = g2 > 0.0 ? -2.0 * g.dot(result.u) / g2 : 0.0;
  result.stationarity = (2.0 * result.u + lambda * g).norm();
}

namespace {

bool tolerancesMet(const CorrectionResult& r, double delta_phi, const CorrectionTolerances& tol) {
  return r.constraint_residual <= tol.relative_constraint * std::abs(delta_phi) &&
         r.stationarity <= tol.stationarity * std::max(1.0, r.u.norm());
}

}  // namespace

CorrectionResult ProjectionSqpSolver::solve(WindowedFeature& feature, double delta_phi,
                                            const Eigen::VectorXd& u_h,
                                            const CorrectionTolerances& tolerances) const {
  CorrectionResult result;
  result.u = Eigen::VectorXd::Zero(u_h.size());
  if (u_h.squaredNorm() == 0.0) {
    result.status = CorrectionStatus::kNoPush;
    return result;
  }
  if (delta_phi == 0.0) {
    result.status = CorrectionStatus::kNoFeatureChange;
    return result;
  }
  // c(u) = Φ_i(ξ(u)) − Φ_i(ξ_H) over the window's segments; c(0) = −ΔΦ_i, c(u_H) = 0.
  const double base = feature.value(result.u);
  const double target = base + delta_phi;
  ++result.evaluations;

  Eigen::VectorXd u = result.u, g;
  double c = feature.value(u, g) - target;
  ++result.evaluations;
  if (g.squaredNorm() == 0.0) {
    // Flat at 0 (e.g. a proximity feature whose disc the window never enters): start from the
    // person's own push, which is feasible.
    u = u_h;
    c = feature.value(u, g) - target;
    ++result.evaluations;
  }
  const double rho = 1.0;  // merit weight in units of u²/feature; rescaled by the multiplier below
  for (int it = 0; it < tolerances.max_iterations; ++it) {
    result.iterations = it + 1;
    const double g2 = g.squaredNorm();
    if (g2 == 0.0) {
      result.u = u;
      result.status = CorrectionStatus::kUnreachable;
      measureOptimality(feature, target, result);
      return result;
    }
    const Eigen::VectorXd projected = g * ((g.dot(u) - c) / g2);
    const double multiplier = 2.0 * projected.norm() / std::sqrt(g2);  // |λ| of the linearised problem
    const double weight = std::max(rho, 2.0 * multiplier);
    const double merit = u.squaredNorm() + weight * std::abs(c);
    // Backtrack on the ℓ1 merit; the full step is almost always accepted.
    double step = 1.0;
    Eigen::VectorXd candidate, candidate_g;
    double candidate_c = 0.0;
    for (int halving = 0; halving < 30; ++halving) {
      candidate = u + step * (projected - u);
      candidate_c = feature.value(candidate, candidate_g) - target;
      ++result.evaluations;
      if (candidate.squaredNorm() + weight * std::abs(candidate_c) <= merit + 1e-16 * (1.0 + merit)) break;
      step *= 0.5;
    }
    u = candidate;
    c = candidate_c;
    g = candidate_g;
    result.u = u;
    result.constraint_residual = std::abs(c);
    const double gg = g.squaredNorm();
    const double lambda = gg > 0.0 ? -2.0 * g.dot(u) / gg : 0.0;
    result.stationarity = (2.0 * u + lambda * g).norm();
    if (tolerancesMet(result, delta_phi, tolerances)) {
      result.status = CorrectionStatus::kConverged;
      return result;
    }
  }
  result.status = CorrectionStatus::kNotConverged;
  return result;
}

}  // namespace phri
