#pragma once
/// @file
/// The optimal correction u*_H of Bobu et al. 2018 (eq. 5): the smallest push that
/// produces the same value of one feature as the person's push did,
///   minimise ‖u‖²  subject to  Φ_i(ξ_R + μA⁻¹U) = Φ_i(ξ_H).

#include <Eigen/Core>
#include <optional>
#include <string>

#include <phri/inference/windowed_feature.hpp>
#include <phri/messages/beta_estimate.hpp>

namespace phri {

struct CorrectionTolerances {
  double relative_constraint = 1e-9;  ///< |c| <= this · |ΔΦ_i|
  double stationarity = 1e-8;         ///< ‖2u + λ∇c‖ <= this · max(1, ‖u‖)
  int max_iterations = 50;
};

/// Solves eq. 5 for one feature. `delta_phi` is Φ_i(ξ_H) − Φ_i(ξ_R) and `u_h` the
/// person's push (a feasible point).
class OptimalCorrectionSolver {
 public:
  virtual ~OptimalCorrectionSolver() = default;
  virtual std::string name() const = 0;
  virtual CorrectionResult solve(WindowedFeature& feature, double delta_phi, const Eigen::VectorXd& u_h,
                                 const CorrectionTolerances& tolerances) const = 0;
};

/// Newton's method on the KKT conditions 2u + λ∇c(u) = 0, c(u) = 0 (Nocedal & Wright,
/// Numerical Optimization, 2nd ed., §18.1), c(u) = Φ_i(ξ(u)) − Φ_i(ξ_H), with analytic
/// constraint gradients and backtracking on the ℓ1 merit ‖u‖² + ρ|c|.
///
/// The first `projection_steps` iterations drop the constraint's curvature from the Hessian of
/// the Lagrangian (Gauss–Newton): each is the minimum-norm point of the linearised constraint,
/// u⁺ = g (gᵀu − c)/‖g‖², and costs one gradient. That converges linearly at a rate ∝ |λ|·‖∇²c‖,
/// which is tiny for most pushes (|μ| = 0.01 keeps c nearly linear), so most solves end here in
/// 3–6 iterations. When it has not, the full Newton–KKT step follows, with ∇²c from forward
/// differences of the analytic gradient (dof extra gradients): on the authors' pilot pushes
/// this is what converges the few strongly curved cases (human, cup) that stall at
/// stationarity ≈ 1e-7 under Gauss–Newton alone.
class ProjectionSqpSolver : public OptimalCorrectionSolver {
 public:
  explicit ProjectionSqpSolver(int projection_steps = 6) : projection_steps_(projection_steps) {}
  std::string name() const override { return "newton"; }
  CorrectionResult solve(WindowedFeature& feature, double delta_phi, const Eigen::VectorXd& u_h,
                         const CorrectionTolerances& tolerances) const override;

 private:
  int projection_steps_;
};

/// The same problem solved by Ipopt (interior point, Wächter & Biegler 2006) with analytic
/// gradients and a limited-memory quasi-Newton Hessian. Slower (MUMPS per-call overhead);
/// kept as an independent check of ProjectionSqpSolver.
class IpoptCorrectionSolver : public OptimalCorrectionSolver {
 public:
  std::string name() const override { return "ipopt"; }
  CorrectionResult solve(WindowedFeature& feature, double delta_phi, const Eigen::VectorXd& u_h,
                         const CorrectionTolerances& tolerances) const override;
};

/// Measures how well `u` solves the problem: constraint residual and stationarity.
void measureOptimality(WindowedFeature& feature, double target, CorrectionResult& result);
/// True when `result`'s residuals are within `tolerances` for a change of `delta_phi`.
bool meetsTolerances(const CorrectionResult& result, double delta_phi, const CorrectionTolerances& tolerances);
/// The outcome without solving when there is nothing to solve (u_H = 0, or ΔΦ_i = 0: u* = 0);
/// std::nullopt otherwise. Every solver starts with it.
std::optional<CorrectionResult> trivialCorrection(double delta_phi, const Eigen::VectorXd& u_h);

}  // namespace phri
