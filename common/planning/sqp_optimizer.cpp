// TrajOpt's sequential convex optimisation (Schulman et al., IJRR 2014, Algorithm 1).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include <phri/planning/optimizers.hpp>
#include <phri/planning/sqp_model.hpp>

namespace phri {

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

namespace {

/// Adds to the problem's measured pairs every (segment, pair) the trial violates that the model
/// at `current` lacks: they were beyond the check distance there, so the QP could not see them,
/// and shrinking the box alone takes several QPs to grow it back past them. Linearised at the
/// iterate, where their gradient is valid, they let the next QP avoid them. Returns the
/// segments (ascending) that gained a pair.
std::vector<int> modelMissedPairs(TrajectoryProblem& problem, const SqpIterate& current, const SqpIterate& trial) {
  std::set<std::pair<int, int>> modelled;
  for (const CollisionTerm& term : current.terms) modelled.insert({term.segment, term.pair});
  std::set<int> segments;
  for (const CollisionTerm& term : trial.terms) {
    if (term.value > 0.0 && !modelled.count({term.segment, term.pair}) && problem.measurePair(term.segment, term.pair)) {
      segments.insert(term.segment);
    }
  }
  return {segments.begin(), segments.end()};
}

}  // namespace

IpoptSettings sqpQpSettings(const PlannerOptions& o) {
  IpoptSettings s;
  s.tolerance = o.qp_tolerance;
  s.constraint_tolerance = 1e-8;
  s.max_iterations = 100;
  s.mu_init = o.qp_mu_init;
  s.bound_push = o.qp_bound_push;
  s.least_squares_multipliers = false;
  s.linear_solver = o.linear_solver;
  return s;
}

OptimizerOutcome optimizeSqp(TrajectoryProblem& problem, const Eigen::MatrixXd& seed, IpoptSolver& qp_solver,
                             double trust_box, const SqpStepObserver& on_step, const SqpQpSolution* first_qp_start,
                             bool observe_trials) {
  const PlannerOptions& o = problem.options();
  const int n = problem.numVariables();
  OptimizerOutcome outcome;
  const long ipopt_before = qp_solver.totalIterations();

  problem.clearMeasuredPairs();
  SqpIterate current;
  current.x = problem.variables(seed);
  {
    Eigen::VectorXd lower, upper;
    problem.bounds(lower, upper);
    current.x = current.x.cwiseMax(lower).cwiseMin(upper);
  }
  evaluateIterate(problem, current, true);

  SparseQp qp;
  std::vector<ConvexModelRow> rows, previous_rows;
  IpoptOutcome previous;  // the last solved QP, for a warm start of the next
  bool moved = true;      // the iterate changed since `previous` was solved
  if (o.qp_warm_start && first_qp_start && first_qp_start->solution.solved && first_qp_start->num_step_variables == n) {
    previous = first_qp_start->solution;
    previous_rows = first_qp_start->rows;
    outcome.first_qp_started = true;
  }
  SqpIterate trial;
  double penalty = o.initial_penalty;
  double trust = trust_box > 0.0 ? trust_box : o.trust_box;
  const double initial_trust = trust;
  bool iteration_limit = false;
  SqpStop stop = SqpStop::kIterationLimit;
  for (int level = 0; level <= o.max_penalty_increases; ++level) {
    iteration_limit = true;
    stop = SqpStop::kIterationLimit;
    for (int iteration = 0; iteration < o.max_sqp_iterations; ++iteration) {
      const double merit = current.cost + penalty * current.violation;
      bool converged = false, accepted = false;
      while (!accepted && !converged) {
        buildConvexModel(problem, current, penalty, trust, qp, o.qp_warm_start ? &rows : nullptr);
        Eigen::VectorXd z0 = Eigen::VectorXd::Zero(qp.n);
        std::optional<IpoptDualStart> duals;
        if (o.qp_warm_start && previous.solved) {
          duals = dualStartFrom(previous_rows, previous, rows, qp, n, !moved, 1.0, z0);
          duals->push = o.qp_warm_bound_push;
          duals->mu_init = o.qp_warm_mu_init;
        }
        IpoptOutcome solved = qp_solver.solve(qp, z0, duals ? &*duals : nullptr);
        if (++outcome.subproblems == 1) outcome.first_qp_iterations = solved.iterations;
        moved = false;
        if (o.qp_warm_start) {
          previous = solved;
          std::swap(previous_rows, rows);
        }
        if (!solved.solved) {
          trust *= o.trust_shrink;
          converged = trust < o.min_trust_box;
          if (converged) stop = SqpStop::kTrustCollapsed;
          continue;
        }
        // The model merit at Δ is merit(x) + the model's value with its slacks at their optimum.
        const double predicted = -modelValue(problem, current, penalty, qp, solved.x) + penalty * current.violation;
        if (predicted < o.min_approx_improve || predicted < o.min_approx_improve_frac * std::abs(merit)) {
          converged = true;
          stop = trust >= initial_trust ? SqpStop::kModelStationary : SqpStop::kStalled;
          break;
        }
        // With gradients at once: they cost little next to the distances, and an accepted
        // trial (about half of them) needs them for the next model.
        trial.x = current.x + solved.x.head(n);
        if (on_step && observe_trials) on_step(problem.waypoints(trial.x), std::numeric_limits<double>::quiet_NaN());
        // On the current iterate's sub-step grid: a grid that moved with the step would judge
        // it on configurations the model never saw (a longer segment gains a sub-step).
        problem.freezeSubsteps(current.w, 1.0, 1);
        evaluateIterate(problem, trial, true);
        const double actual = merit - (trial.cost + penalty * trial.violation);
        if (actual / predicted > o.improve_ratio_threshold) {
          // The next model on the new iterate's own grid, where the step changed it.
          const std::vector<int> regridded = problem.segmentsOffTheGrid(trial.w);
          problem.unfreezeSubsteps();
          std::swap(current, trial);
          moved = true;
          refreshIterate(problem, current, regridded);
          trust = std::min(trust * o.trust_expand, 10.0 * o.trust_box);
          accepted = true;
          ++outcome.iterations;
          if (on_step && !observe_trials) on_step(current.w, current.cost);
        } else {
          problem.unfreezeSubsteps();
          // A trial that met pairs the model lacked: the model, not the box, was wrong.
          const std::vector<int> remodelled_segments =
              o.missed_pair_shrink > 0.0 ? modelMissedPairs(problem, current, trial) : std::vector<int>{};
          const bool remodelled = !remodelled_segments.empty();
          refreshIterate(problem, current, remodelled_segments);
          trust *= remodelled ? o.missed_pair_shrink : o.trust_shrink;
          converged = trust < o.min_trust_box;
          if (converged) stop = SqpStop::kTrustCollapsed;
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
  problem.clearMeasuredPairs();
  if (o.qp_warm_start && previous.solved && !moved) outcome.last_qp = {std::move(previous_rows), std::move(previous), n};
  outcome.stop = stop;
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
