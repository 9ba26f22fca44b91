#pragma once
/// @file
/// The convex model of TrajOpt's sequential convex optimisation (Schulman et al., IJRR 2014,
/// section 3.2) at one iterate: the quadratic efficiency term exact, features and collision
/// and goal constraints linearised, the constraints as ℓ1 penalties through slacks.

#include <Eigen/Core>
#include <tuple>
#include <vector>

#include <phri/planning/ipopt_solver.hpp>
#include <phri/planning/trajectory_problem.hpp>

namespace phri {

/// Everything the merit needs at one iterate.
struct SqpIterate {
  Eigen::MatrixXd w;
  Eigen::VectorXd x;
  double cost = 0.0;
  Eigen::VectorXd gradient;
  std::vector<CollisionTerm> terms;
  Eigen::VectorXd goal;
  Eigen::MatrixXd goal_jacobian;
  double violation = 0.0;  ///< Σ max(0, collision value) + Σ |goal residual|
};

/// Fills `it` at it.x: waypoints, cost, collision terms and goal residual (with their
/// derivatives when `with_gradients`), and the violation.
void evaluateIterate(TrajectoryProblem& problem, SqpIterate& it, bool with_gradients);
/// Recomputes it's collision terms (with gradients) of the listed segments alone
/// (TrajectoryProblem::refreshCollisionTerms), and its violation.
void refreshIterate(TrajectoryProblem& problem, SqpIterate& it, const std::vector<int>& segments);

/// What one row of a convex model stands for, so the next QP of the same SQP can start from
/// this one's multipliers: a velocity row (segment t, item = joint j), a collision row
/// (segment, item = pair, s = sub-step; its hinge slack the QP variable `slack`) or a goal row
/// (item = its index; slacks s⁺ `slack` and s⁻ `slack_minus`).
struct ConvexModelRow {
  enum Kind { kVelocity, kCollision, kGoal };
  Kind kind = kVelocity;
  int segment = -1;
  int item = 0;
  double s = 0.0;
  int slack = -1, slack_minus = -1;
  bool operator<(const ConvexModelRow& other) const {
    return std::tie(kind, segment, item, s) < std::tie(other.kind, other.segment, other.item, other.s);
  }
};

/// The last QP an SQP solved at its final iterate, with what each of its rows stands for: the
/// next SQP on the same path (a replan seeded with the rest of this plan) can start its first
/// QP from these multipliers.
struct SqpQpSolution {
  std::vector<ConvexModelRow> rows;
  IpoptOutcome solution;
  int num_step_variables = 0;  ///< (waypoints − 1) · dof: the QP's variables before the slacks
};

/// `last` laid out for a problem whose waypoint t is `last`'s waypoint t + shift: the rows of
/// the segments (and velocity rows) before the new start left out, every segment index and the
/// step's variables moved down by `shift` waypoints, the slacks kept in their order.
SqpQpSolution shiftedQpSolution(const SqpQpSolution& last, int shift, int dof);

/// The convex model at `at` as a QP in (Δ, t, s⁺, s⁻): Δ the step within the trust box (and
/// the joint limits), t ≥ 0 the hinge slacks of the collision terms, s± ≥ 0 the split goal
/// residuals, each slack costing `penalty`. Its objective plus merit(at) is the model merit.
/// With qp_presolve, rows that no Δ in the trust box can make active are left out (exact: the
/// QP's solution is the same), as are their slacks: each row costs Ipopt a slack, two
/// multipliers and fill in its KKT matrix, and within a trust box of a few centimetres most
/// velocity rows and the far collision terms cannot bind. `rows`, when given, gets what each
/// row stands for.
void buildConvexModel(TrajectoryProblem& problem, const SqpIterate& at, double penalty, double trust, SparseQp& qp,
                      std::vector<ConvexModelRow>* rows = nullptr);

/// A primal-dual start for `qp` (laid out as `rows`) from the solved QP before it in the same
/// SQP (`previous`, laid out as `previous_rows`): the step's bound multipliers as they were,
/// each row and slack that stands for the same thing as before its multiplier, new ones 0 (rows)
/// or `fresh` (slack bounds). `x0` gets the previous step and slacks when the model is at the
/// same iterate (a rejected step: the same model in a smaller box), else stays as it is.
IpoptDualStart dualStartFrom(const std::vector<ConvexModelRow>& previous_rows, const IpoptOutcome& previous,
                             const std::vector<ConvexModelRow>& rows, const SparseQp& qp, int num_step_variables,
                             bool same_iterate, double fresh, Eigen::VectorXd& x0);

/// The convex model's value at the step z.head(numVariables()) with every hinge and goal slack
/// at its exact optimum (an interior point leaves them a little above it, and summed over
/// hundreds of rows that is as large as the improvements the SQP decides on). The model
/// merit at the step is merit(at) + this − penalty · at.violation.
double modelValue(const TrajectoryProblem& problem, const SqpIterate& at, double penalty, const SparseQp& qp,
                  const Eigen::VectorXd& z);

}  // namespace phri
