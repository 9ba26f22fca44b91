#include <phri/planning/sqp_model.hpp>

#include <algorithm>
#include <cmath>
#include <map>

namespace phri {
namespace {

/// A collision term's row over the step: its gradient at the sub-step, split between the
/// segment's two waypoints by the interpolation weights (waypoint 0 does not move).
void termRow(const TrajectoryProblem& problem, const CollisionTerm& term, std::vector<std::pair<int, double>>& entries) {
  entries.clear();
  for (int j = 0; j < problem.dof(); ++j) {
    if (term.segment >= 1 && term.s != 1.0) entries.push_back({problem.index(term.segment, j), (1.0 - term.s) * term.gradient[j]});
    entries.push_back({problem.index(term.segment + 1, j), term.s * term.gradient[j]});
  }
}

}  // namespace

namespace {

double violation(const SqpIterate& it) {
  double total = it.goal.lpNorm<1>();
  for (const CollisionTerm& term : it.terms) total += std::max(0.0, term.value);
  return total;
}

}  // namespace

void evaluateIterate(TrajectoryProblem& problem, SqpIterate& it, bool with_gradients) {
  it.w = problem.waypoints(it.x);
  it.cost = problem.cost(it.w, with_gradients ? &it.gradient : nullptr);
  problem.collisionTerms(it.w, it.terms, with_gradients);
  problem.goalResidual(it.w, it.goal, with_gradients ? &it.goal_jacobian : nullptr);
  it.violation = violation(it);
}

void refreshIterate(TrajectoryProblem& problem, SqpIterate& it, const std::vector<int>& segments) {
  problem.refreshCollisionTerms(it.w, it.terms, segments, true);
  it.violation = violation(it);
}

void buildConvexModel(TrajectoryProblem& problem, const SqpIterate& at, double penalty, double trust, SparseQp& qp,
                      std::vector<ConvexModelRow>* rows) {
  if (rows) rows->clear();
  const auto describe = [&](ConvexModelRow row) {
    if (rows) rows->push_back(row);
  };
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
  std::vector<std::pair<int, double>> entries;
  const auto largest = [&](const CollisionTerm& term) {
    termRow(problem, term, entries);
    double value = term.value;
    for (const auto& [i, c] : entries) value += std::max(c * box_lower[i], c * box_upper[i]);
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
      describe({ConvexModelRow::kVelocity, t, j});
    }
  }
  // value + ∂valueᵀ(Δ interpolated) ≤ t.
  for (int slack = 0; slack < num_terms; ++slack) {
    const CollisionTerm& term = at.terms[kept[slack]];
    termRow(problem, term, entries);
    entries.push_back({n + slack, -1.0});
    qp.addRow(entries, -2e19, -term.value);
    describe({ConvexModelRow::kCollision, term.segment, term.pair, term.s, n + slack});
  }
  // goal + J Δ_last = s⁺ − s⁻.
  for (int r = 0; r < num_goal; ++r) {
    entries.clear();
    for (int j = 0; j < dof; ++j) entries.push_back({problem.index(N - 1, j), at.goal_jacobian(r, j)});
    entries.push_back({n + num_terms + r, -1.0});
    entries.push_back({n + num_terms + num_goal + r, 1.0});
    qp.addRow(entries, -at.goal[r], -at.goal[r]);
    describe({ConvexModelRow::kGoal, -1, r, 0.0, n + num_terms + r, n + num_terms + num_goal + r});
  }
}

IpoptDualStart dualStartFrom(const std::vector<ConvexModelRow>& previous_rows, const IpoptOutcome& previous,
                             const std::vector<ConvexModelRow>& rows, const SparseQp& qp, int num_step_variables,
                             bool same_iterate, double fresh, Eigen::VectorXd& x0) {
  const int n = num_step_variables;
  IpoptDualStart start;
  start.lower_bound_multipliers = Eigen::VectorXd::Constant(qp.n, fresh);
  start.upper_bound_multipliers = Eigen::VectorXd::Zero(qp.n);  // slacks have no upper bound
  start.constraint_multipliers = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rows.size()));
  start.lower_bound_multipliers.head(n) = previous.lower_bound_multipliers.head(n);
  start.upper_bound_multipliers.head(n) = previous.upper_bound_multipliers.head(n);
  if (same_iterate) x0.head(n) = previous.x.head(n);
  std::map<ConvexModelRow, int> before;
  for (int i = 0; i < static_cast<int>(previous_rows.size()); ++i) before.emplace(previous_rows[i], i);
  for (int i = 0; i < static_cast<int>(rows.size()); ++i) {
    const auto found = before.find(rows[i]);
    if (found == before.end()) continue;
    const ConvexModelRow& old = previous_rows[found->second];
    start.constraint_multipliers[i] = previous.constraint_multipliers[found->second];
    for (const auto& [now, then] : {std::pair{rows[i].slack, old.slack}, std::pair{rows[i].slack_minus, old.slack_minus}}) {
      if (now < 0 || then < 0) continue;
      start.lower_bound_multipliers[now] = previous.lower_bound_multipliers[then];
      if (same_iterate) x0[now] = previous.x[then];
    }
  }
  return start;
}

SqpQpSolution shiftedQpSolution(const SqpQpSolution& last, int shift, int dof) {
  const IpoptOutcome& before = last.solution;
  const int moved = shift * dof;
  const int n_before = last.num_step_variables, n = n_before - moved;
  const Eigen::Index slacks = before.x.size() - n_before;
  SqpQpSolution shifted;
  shifted.num_step_variables = n;
  IpoptOutcome& after = shifted.solution;
  after.solved = before.solved;
  after.status = before.status;
  after.iterations = before.iterations;
  after.objective = before.objective;
  const auto move = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd out(n + slacks);
    out << v.segment(moved, n), v.tail(slacks);
    return out;
  };
  after.x = move(before.x);
  after.lower_bound_multipliers = move(before.lower_bound_multipliers);
  after.upper_bound_multipliers = move(before.upper_bound_multipliers);
  std::vector<double> multipliers;
  for (size_t i = 0; i < last.rows.size(); ++i) {
    ConvexModelRow row = last.rows[i];
    if (row.kind != ConvexModelRow::kGoal) {
      row.segment -= shift;
      // Velocity rows start at segment 1 (the first segment's limits are bounds on waypoint 1).
      if (row.segment < (row.kind == ConvexModelRow::kVelocity ? 1 : 0)) continue;
    }
    if (row.slack >= 0) row.slack -= moved;
    if (row.slack_minus >= 0) row.slack_minus -= moved;
    shifted.rows.push_back(row);
    multipliers.push_back(before.constraint_multipliers[static_cast<Eigen::Index>(i)]);
  }
  after.constraint_multipliers = Eigen::Map<const Eigen::VectorXd>(multipliers.data(), static_cast<Eigen::Index>(multipliers.size()));
  return shifted;
}

double modelValue(const TrajectoryProblem& problem, const SqpIterate& at, double penalty, const SparseQp& qp,
                  const Eigen::VectorXd& z) {
  const int n = problem.numVariables(), dof = problem.dof(), N = problem.numWaypoints();
  Eigen::VectorXd step = Eigen::VectorXd::Zero(qp.n);
  step.head(n) = z.head(n);
  double value = qp.value(step);  // gradient and efficiency terms: the slacks at zero cost nothing
  std::vector<std::pair<int, double>> entries;
  for (const CollisionTerm& term : at.terms) {
    termRow(problem, term, entries);
    double row = term.value;
    for (const auto& [i, c] : entries) row += c * z[i];
    value += penalty * std::max(0.0, row);
  }
  for (int r = 0; r < at.goal.size(); ++r) {
    double row = at.goal[r];
    for (int j = 0; j < dof; ++j) row += at.goal_jacobian(r, j) * z[problem.index(N - 1, j)];
    value += penalty * std::abs(row);
  }
  return value;
}

}  // namespace phri
