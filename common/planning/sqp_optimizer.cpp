// TrajOpt's sequential convex optimisation (Schulman et al., IJRR 2014, Algorithm 1).
#include <algorithm>
#include <cmath>

#include "planning/optimizers.hpp"

namespace phri {
namespace {

/// Everything the merit needs at one iterate.
struct Iterate {
  Eigen::MatrixXd w;
  Eigen::VectorXd x;
  double cost = 0.0;
  Eigen::VectorXd gradient;
  std::vector<CollisionTerm> terms;
  Eigen::VectorXd goal;
  Eigen::MatrixXd goal_jacobian;
  double violation = 0.0;  ///< Σ max(0, collision value) + Σ |goal residual|
};

void evaluate(TrajectoryProblem& problem, Iterate& it, bool with_gradients) {
  it.w = problem.waypoints(it.x);
  it.cost = problem.cost(it.w, with_gradients ? &it.gradient : nullptr);
  problem.collisionTerms(it.w, it.terms, with_gradients);
  problem.goalResidual(it.w, it.goal, with_gradients ? &it.goal_jacobian : nullptr);
  it.violation = it.goal.lpNorm<1>();
  for (const CollisionTerm& term : it.terms) it.violation += std::max(0.0, term.value);
}

/// The convex model at `at` as a QP in (Δ, t, s⁺, s⁻): Δ the step, t ≥ 0 the hinge slacks of
/// the collision terms, s± ≥ 0 the split goal residuals (TrajOpt section 3.2).
/// With qp_presolve, rows that no Δ in the trust box can make active are left out (exact: the
/// QP's solution is the same), as are their slacks: each row costs Ipopt a slack, two multipliers and
/// fill in its KKT matrix, and within a trust box of a few centimetres most velocity rows and
/// the far collision terms cannot bind.
void buildQp(TrajectoryProblem& problem, const Iterate& at, double penalty, double trust, SparseQp& qp) {
  const int n = problem.numVariables(), dof = problem.dof(), N = problem.numWaypoints();
  const int num_goal = static_cast<int>(at.goal.size());
  const bool presolve = problem.options().qp_presolve;

  Eigen::VectorXd lower, upper;
  problem.bounds(lower, upper);
  const Eigen::VectorXd& max_step = problem.maxStep();
  Eigen::VectorXd box_lower(n), box_upper(n);
  for (int i = 0; i < n; ++i) {
    box_lower[i] = std::max(lower[i] - at.x[i], -trust);
    box_upper[i] = std::min(upper[i] - at.x[i], trust);
    if (lower[i] == upper[i]) box_lower[i] = box_upper[i] = 0.0;  // fixed goal joints
  }
  // Velocity limits of the first segment bound waypoint 1 alone.
  for (int j = 0; j < dof; ++j) {
    const int i = problem.index(1, j);
    const double step = at.w(1, j) - at.w(0, j);
    box_lower[i] = std::max(box_lower[i], -max_step[j] - step);
    box_upper[i] = std::min(box_upper[i], max_step[j] - step);
    if (box_lower[i] > box_upper[i]) box_lower[i] = box_upper[i] = std::clamp(0.0, box_lower[i], box_upper[i]);
  }
  // A collision term's largest value over the box: value + Σ max(coefficient · bound).
  const auto largest = [&](const CollisionTerm& term) {
    double value = term.value;
    for (int j = 0; j < dof; ++j) {
      const auto reach = [&](int i, double weight) {
        const double c = weight * term.gradient[j];
        return std::max(c * box_lower[i], c * box_upper[i]);
      };
      if (term.segment >= 1) value += reach(problem.index(term.segment, j), 1.0 - term.s);
      value += reach(problem.index(term.segment + 1, j), term.s);
    }
    return value;
  };
  std::vector<int> kept;
  for (int k = 0; k < static_cast<int>(at.terms.size()); ++k) {
    if (!presolve || largest(at.terms[k]) > 0.0) kept.push_back(k);
  }
  const int num_terms = static_cast<int>(kept.size());

  qp.reset(n + num_terms + 2 * num_goal);
  problem.efficiencyHessian(qp.h_rows, qp.h_cols, qp.h_values);
  qp.c.head(n) = at.gradient;
  qp.c.tail(num_terms + 2 * num_goal).setConstant(penalty);
  qp.x_lower.head(n) = box_lower;
  qp.x_upper.head(n) = box_upper;
  qp.x_lower.tail(num_terms + 2 * num_goal).setZero();
  for (int t = 1; t + 1 < N; ++t) {
    for (int j = 0; j < dof; ++j) {
      if (max_step[j] >= 1e19) continue;
      const int next = problem.index(t + 1, j), here = problem.index(t, j);
      const double step = at.w(t + 1, j) - at.w(t, j);
      if (presolve && box_lower[next] - box_upper[here] >= -max_step[j] - step &&
          box_upper[next] - box_lower[here] <= max_step[j] - step) {
        continue;  // cannot bind within the box
      }
      qp.addRow({{next, 1.0}, {here, -1.0}}, -max_step[j] - step, max_step[j] - step);
    }
  }
  // value + ∂valueᵀ(Δ interpolated) ≤ t.
  std::vector<std::pair<int, double>> entries;
  for (int slack = 0; slack < num_terms; ++slack) {
    const CollisionTerm& term = at.terms[kept[slack]];
    entries.clear();
    for (int j = 0; j < dof; ++j) {
      if (term.segment >= 1 && (1.0 - term.s) != 0.0) entries.push_back({problem.index(term.segment, j), (1.0 - term.s) * term.gradient[j]});
      entries.push_back({problem.index(term.segment + 1, j), term.s * term.gradient[j]});
    }
    entries.push_back({n + slack, -1.0});
    qp.addRow(entries, -2e19, -term.value);
  }
  // goal + J Δ_last = s⁺ − s⁻.
  for (int r = 0; r < num_goal; ++r) {
    entries.clear();
    for (int j = 0; j < dof; ++j) entries.push_back({problem.index(N - 1, j), at.goal_jacobian(r, j)});
    entries.push_back({n + num_terms + r, -1.0});
    entries.push_back({n + num_terms + num_goal + r, 1.0});
    qp.addRow(entries, -at.goal[r], -at.goal[r]);
  }
}

}  // namespace

double maxViolation(TrajectoryProblem& problem, const Eigen::MatrixXd& w) {
  std::vector<CollisionTerm> terms;
  problem.collisionTerms(w, terms, false);
  return maxViolation(problem, w, terms);
}

double maxViolation(TrajectoryProblem& problem, const Eigen::MatrixXd& w, const std::vector<CollisionTerm>& terms) {
  double worst = 0.0;
  for (const CollisionTerm& term : terms) {
    worst = std::max(worst, term.value - problem.options().margin_buffer);
  }
  Eigen::VectorXd goal;
  problem.goalResidual(w, goal, nullptr);
  if (goal.size()) worst = std::max(worst, goal.lpNorm<Eigen::Infinity>());
  const Eigen::VectorXd& max_step = problem.maxStep();
  for (int t = 0; t + 1 < w.rows(); ++t) {
    for (int j = 0; j < w.cols(); ++j) worst = std::max(worst, std::abs(w(t + 1, j) - w(t, j)) - max_step[j]);
  }
  return worst;
}

OptimizerOutcome optimizeSqp(TrajectoryProblem& problem, const Eigen::MatrixXd& seed, IpoptSolver& qp_solver,
                             double trust_box) {
  const PlannerOptions& o = problem.options();
  const int n = problem.numVariables();
  OptimizerOutcome outcome;
  const long ipopt_before = qp_solver.totalIterations();

  Iterate current;
  current.x = problem.variables(seed);
  {
    Eigen::VectorXd lower, upper;
    problem.bounds(lower, upper);
    current.x = current.x.cwiseMax(lower).cwiseMin(upper);
  }
  evaluate(problem, current, true);

  SparseQp qp;
  Iterate trial;
  double penalty = o.initial_penalty;
  double trust = trust_box > 0.0 ? trust_box : o.trust_box;
  bool iteration_limit = false;
  for (int level = 0; level <= o.max_penalty_increases; ++level) {
    iteration_limit = true;
    for (int iteration = 0; iteration < o.max_sqp_iterations; ++iteration) {
      const double merit = current.cost + penalty * current.violation;
      bool converged = false, accepted = false;
      while (!accepted && !converged) {
        buildQp(problem, current, penalty, trust, qp);
        Eigen::VectorXd z0 = Eigen::VectorXd::Zero(qp.n);
        const IpoptOutcome solved = qp_solver.solve(qp, z0);
        ++outcome.subproblems;
        if (!solved.solved) {
          trust *= o.trust_shrink;
          converged = trust < o.min_trust_box;
          continue;
        }
        // The model merit at Δ is merit(x) + QP objective (hinge slacks at their optimum).
        const double predicted = -qp.value(solved.x) + penalty * current.violation;
        if (predicted < o.min_approx_improve || predicted < o.min_approx_improve_frac * std::abs(merit)) {
          converged = true;
          break;
        }
        // With gradients at once: they cost little next to the distances, and an accepted
        // trial (about half of them) needs them for the next model.
        trial.x = current.x + solved.x.head(n);
        evaluate(problem, trial, true);
        const double actual = merit - (trial.cost + penalty * trial.violation);
        if (actual / predicted > o.improve_ratio_threshold) {
          std::swap(current, trial);
          trust = std::min(trust * o.trust_expand, 10.0 * o.trust_box);
          accepted = true;
          ++outcome.iterations;
        } else {
          trust *= o.trust_shrink;
          converged = trust < o.min_trust_box;
        }
      }
      if (converged) {
        iteration_limit = false;
        break;
      }
    }
    if (maxViolation(problem, current.w, current.terms) <= o.constraint_tolerance) break;
    if (level == o.max_penalty_increases) break;
    penalty *= o.penalty_scale;
    trust = std::max(trust, o.min_trust_box / o.trust_shrink * 1.5);  // as TrajOpt: room to move again
  }
  outcome.waypoints = current.w;
  outcome.cost = current.cost;
  outcome.max_violation = maxViolation(problem, current.w, current.terms);
  outcome.ipopt_iterations = qp_solver.totalIterations() - ipopt_before;
  if (outcome.max_violation <= o.constraint_tolerance) {
    outcome.status = iteration_limit ? OptimizerStatus::kIterationLimit : OptimizerStatus::kConverged;
    outcome.message = iteration_limit ? "SQP iteration limit reached; constraints hold" : "converged";
  } else {
    outcome.status = iteration_limit ? OptimizerStatus::kIterationLimit : OptimizerStatus::kInfeasible;
    outcome.message = "constraints violated by " + std::to_string(outcome.max_violation) + " after " +
                      std::to_string(o.max_penalty_increases) + " penalty increases";
  }
  return outcome;
}

}  // namespace phri
