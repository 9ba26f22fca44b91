#include <phri/inference/optimal_correction.hpp>

#include <Eigen/LU>
#include <cmath>

namespace phri {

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

bool meetsTolerances(const CorrectionResult& r, double delta_phi, const CorrectionTolerances& tol) {
  return r.constraint_residual <= tol.relative_constraint * std::abs(delta_phi) &&
         r.stationarity <= tol.stationarity * std::max(1.0, r.u.norm());
}

std::optional<CorrectionResult> trivialCorrection(double delta_phi, const Eigen::VectorXd& u_h) {
  if (u_h.squaredNorm() != 0.0 && delta_phi != 0.0) return std::nullopt;
  CorrectionResult result;
  result.u = Eigen::VectorXd::Zero(u_h.size());
  result.status = u_h.squaredNorm() == 0.0 ? CorrectionStatus::kNoPush : CorrectionStatus::kNoFeatureChange;
  return result;
}

CorrectionResult ProjectionSqpSolver::solve(WindowedFeature& feature, double delta_phi,
                                            const Eigen::VectorXd& u_h,
                                            const CorrectionTolerances& tolerances) const {
  if (auto trivial = trivialCorrection(delta_phi, u_h)) return *trivial;
  CorrectionResult result;
  result.u = Eigen::VectorXd::Zero(u_h.size());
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
    Eigen::VectorXd target_u = projected;
    if (it >= projection_steps_) {
      // Full Newton–KKT step: [2I + λ∇²c, g; gᵀ, 0] [Δu; λ⁺] = −[2u; c].
      const int n = static_cast<int>(u.size());
      const double lambda = -2.0 * g.dot(u) / g2;
      Eigen::MatrixXd hessian(n, n);
      const double h = 1e-6 * std::max(1.0, u.norm());
      Eigen::VectorXd gh;
      for (int j = 0; j < n; ++j) {
        Eigen::VectorXd uh = u;
        uh[j] += h;
        feature.value(uh, gh);
        ++result.evaluations;
        hessian.col(j) = (gh - g) / h;
      }
      Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + 1, n + 1);
      kkt.topLeftCorner(n, n) = 2.0 * Eigen::MatrixXd::Identity(n, n) + lambda * 0.5 * (hessian + hessian.transpose());
      kkt.topRightCorner(n, 1) = g;
      kkt.bottomLeftCorner(1, n) = g.transpose();
      Eigen::VectorXd rhs(n + 1);
      rhs.head(n) = -2.0 * u;
      rhs[n] = -c;
      const Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
      if (lu.isInvertible()) {
        const Eigen::VectorXd step = lu.solve(rhs);
        if (step.allFinite()) target_u = u + step.head(n);
      }
    }
    const bool newton_phase = it >= projection_steps_;
    // Projection steps backtrack on the ℓ1 merit. Newton steps backtrack on the KKT residual
    // instead: near the solution the ℓ1 merit rejects them (the Maratos effect) although they
    // converge quadratically.
    const auto kkt_residual = [](const Eigen::VectorXd& uu, const Eigen::VectorXd& gg, double cc) {
      const double gg2 = gg.squaredNorm();
      const double lambda = gg2 > 0.0 ? -2.0 * gg.dot(uu) / gg2 : 0.0;
      return (2.0 * uu + lambda * gg).squaredNorm() + cc * cc;
    };
    const double merit = newton_phase ? kkt_residual(u, g, c) : u.squaredNorm() + weight * std::abs(c);
    double step = 1.0;
    Eigen::VectorXd candidate, candidate_g;
    double candidate_c = 0.0;
    for (int halving = 0; halving < 30; ++halving) {
      candidate = u + step * (target_u - u);
      candidate_c = feature.value(candidate, candidate_g) - target;
      ++result.evaluations;
      const double candidate_merit = newton_phase ? kkt_residual(candidate, candidate_g, candidate_c)
                                                  : candidate.squaredNorm() + weight * std::abs(candidate_c);
      if (candidate_merit <= merit + 1e-16 * (1.0 + merit)) break;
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
    if (meetsTolerances(result, delta_phi, tolerances)) {
      result.status = CorrectionStatus::kConverged;
      return result;
    }
  }
  result.status = CorrectionStatus::kNotConverged;
  return result;
}

}  // namespace phri
