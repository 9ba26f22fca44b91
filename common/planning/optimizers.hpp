#pragma once
/// @file
/// The two optimisers of a TrajectoryProblem: TrajOpt's ℓ1-penalty sequential convex
/// optimisation with Ipopt QP subproblems, and one Ipopt NLP over the whole problem.

#include <Eigen/Core>
#include <functional>
#include <string>

#include <phri/planning/ipopt_solver.hpp>
#include <phri/planning/sqp_model.hpp>
#include <phri/planning/trajectory_problem.hpp>

namespace phri {

enum class OptimizerStatus { kConverged, kInfeasible, kIterationLimit };

/// Why the SQP stopped at its last penalty level: the convex model promised less than its
/// tolerance within a trust box at least as large as the starting one (a first-order
/// certificate: no step in that box improves the merit by more); the same only after rejected
/// steps had shrunk the box (no certificate); or every step was rejected until the box shrank
/// below its minimum.
enum class SqpStop { kModelStationary, kStalled, kTrustCollapsed, kIterationLimit };

struct OptimizerOutcome {
  OptimizerStatus status = OptimizerStatus::kIterationLimit;
  std::string message;
  Eigen::MatrixXd waypoints;
  int iterations = 0;          ///< SQP: accepted convexifications; NLP: Ipopt iterations
  int subproblems = 0;         ///< QPs solved (SQP) or NLPs (1)
  long ipopt_iterations = 0;   ///< interior-point iterations over every Ipopt call
  double cost = 0.0;
  double max_violation = 0.0;  ///< largest constraint violation at the result (m, rad)
  SqpStop stop = SqpStop::kIterationLimit;  ///< SQP only
  int first_qp_iterations = 0;   ///< SQP: Ipopt iterations of its first QP
  bool first_qp_started = false;  ///< SQP: the first QP started from `first_qp_start`
  /// SQP with qp_warm_start: its last QP, when it was solved at the returned waypoints (the
  /// SQP stopped on the model's promise); `solution.solved` is false otherwise.
  SqpQpSolution last_qp;
};

/// The Ipopt settings of the SQP's QP solver, from the planner options (qp_*, linear_solver).
IpoptSettings sqpQpSettings(const PlannerOptions& options);

/// Called by the SQP after every accepted step with the new waypoints and their objective
/// (without the penalty), or, with `observe_trials`, with every step a QP proposes before the
/// SQP evaluates it (cost NaN: not evaluated yet): a budgeted replan hands the first good one
/// out early.
using SqpStepObserver = std::function<void(const Eigen::MatrixXd& waypoints, double cost)>;

/// TrajOpt's sequential convex optimisation (Schulman et al., IJRR 2014, Algorithm 1):
/// the ℓ1 merit f(x) + μ(Σ|h_i(x)| + Σ max(0, g_j(x))), convexified at each iterate (quadratic
/// efficiency term exact, features and constraints linearised), each convex model minimised
/// within a box trust region by Ipopt as a QP; steps accepted on the ratio of actual to
/// predicted merit improvement, the trust region shrunk or expanded, and μ raised until the
/// constraints hold. The trust region starts at `trust_box` (≤ 0: the options' trust_box).
/// With qp_warm_start, the first QP starts from `first_qp_start`'s multipliers when given (the
/// last QP of the plan this one replans, laid out for this problem: shiftedQpSolution), as
/// every later QP starts from the one before it.
OptimizerOutcome optimizeSqp(TrajectoryProblem& problem, const Eigen::MatrixXd& seed, IpoptSolver& qp_solver,
                             double trust_box = 0.0, const SqpStepObserver& on_step = {},
                             const SqpQpSolution* first_qp_start = nullptr, bool observe_trials = false);

/// The same problem as one NLP for Ipopt: collision rows min over a segment's sub-steps and a
/// link's pairs (clipped at the check distance), the constant efficiency Hessian as a
/// Gauss–Newton model of the Lagrangian's (or L-BFGS, by option).
OptimizerOutcome optimizeNlp(TrajectoryProblem& problem, const Eigen::MatrixXd& seed, IpoptSolver& nlp_solver);

/// Largest violation of the collision (margin, no buffer), goal and velocity constraints.
double maxViolation(TrajectoryProblem& problem, const Eigen::MatrixXd& waypoints);
/// The same with the collision terms of `waypoints` already at hand.
double maxViolation(TrajectoryProblem& problem, const Eigen::MatrixXd& waypoints, const std::vector<CollisionTerm>& terms);

}  // namespace phri
