#pragma once
/// @file
/// The trajectory optimisation problem both planner modes solve (TrajOpt, Schulman et al.,
/// IJRR 2014, eq. 1 with the costs of Bobu et al. 2018):
///   min_ξ  Σ_i θ_i Φ_i(ξ) + w_e Σ_t ‖w_{t+1} − w_t‖²
///   s.t.   w_0 = start,  goal(w_{N−1}),  joint limits,  |w_{t+1} − w_t| ≤ v_max Δt,
///          sd(link, object | link) ≥ margin at every checked sub-step of every segment.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include <phri/features/feature_set.hpp>
#include <phri/planning/collision.hpp>
#include <phri/planning/planner_options.hpp>

namespace phri {

/// Where the trajectory must end: a joint configuration, or the feature frame's origin at a
/// world position, optionally with the frame's orientation too.
struct PlanningGoal {
  std::optional<Eigen::VectorXd> joints;
  std::optional<Eigen::Vector3d> position;
  std::optional<Eigen::Matrix3d> orientation;  ///< world from feature frame; needs `position`
};


/// One linearised collision constraint: one checked sub-step of one pair in one segment (those
/// within PlannerOptions::substep_row_window of the pair's worst there).
struct CollisionTerm {
  int segment = 0;       ///< between waypoints segment and segment + 1
  double s = 0.0;        ///< sub-step fraction in (0, 1]
  int pair = -1;         ///< CollisionChecker pair
  double value = 0.0;    ///< (margin + buffer) − sd; the constraint is value ≤ 0
  Eigen::VectorXd gradient;  ///< ∂value/∂q at the sub-step configuration
};

/// Objective, constraints and their derivatives in the free variables x: waypoints 1..N−1,
/// row by row (x[(t−1)·dof + j] = w_t[j]). Waypoint 0 is the start and never moves.
class TrajectoryProblem {
 public:
  /// `features` are the weighted features (efficiency excluded), `weights` their θ.
  TrajectoryProblem(const RobotModel& robot, FeatureSet features, Eigen::VectorXd weights, double efficiency_weight,
                    CollisionChecker& checker, FeatureFrame frame, const PlannerOptions& options,
                    Eigen::VectorXd start, PlanningGoal goal, int num_waypoints, double spacing);

  int numWaypoints() const { return num_waypoints_; }
  int dof() const { return dof_; }
  int numVariables() const { return (num_waypoints_ - 1) * dof_; }
  int index(int waypoint, int joint) const { return (waypoint - 1) * dof_ + joint; }
  const Eigen::VectorXd& start() const { return start_; }
  const PlanningGoal& goal() const { return goal_; }
  const PlannerOptions& options() const { return options_; }
  CollisionChecker& checker() { return checker_; }
  double spacing() const { return spacing_; }

  Eigen::MatrixXd waypoints(const Eigen::VectorXd& x) const;
  Eigen::VectorXd variables(const Eigen::MatrixXd& waypoints) const;

  /// Joint limits (continuous joints ±2e19) with a joint goal fixed at the last waypoint.
  void bounds(Eigen::VectorXd& lower, Eigen::VectorXd& upper) const;
  /// Largest |w_{t+1,j} − w_{t,j}| per joint: velocity limit × spacing (+∞ without a limit).
  const Eigen::VectorXd& maxStep() const { return max_step_; }
  /// The same for any robot and spacing, before a problem exists (2e19 without a limit).
  static Eigen::VectorXd maxStep(const RobotModel& robot, double spacing);

  /// The objective; with `gradient` non-null, ∂/∂x into it (resized).
  double cost(const Eigen::MatrixXd& waypoints, Eigen::VectorXd* gradient);
  /// Lower triangle of the efficiency term's Hessian in x (constant, block tridiagonal).
  void efficiencyHessian(std::vector<int>& rows, std::vector<int>& columns, std::vector<double>& values) const;
  /// Φ per weighted feature and the efficiency value, for reports.
  Eigen::VectorXd featureValues(const Eigen::MatrixXd& waypoints);

  /// Goal residual and ∂/∂w_{N−1} (rows × dof): none for a joint goal, p − p_goal (3) for a
  /// position goal, then vec(R − G) (9) with an orientation. The 9 entries are redundant but,
  /// unlike ½Σ r_k × g_k, they vanish only at R = G, not at half-turns.
  void goalResidual(const Eigen::MatrixXd& waypoints, Eigen::VectorXd& residual, Eigen::MatrixXd* jacobian);

  /// Collision terms of every pair within check distance, at the sub-steps within
  /// substep_row_window of the pair's worst in each segment.
  void collisionTerms(const Eigen::MatrixXd& waypoints, std::vector<CollisionTerm>& terms, bool with_gradients);
  /// The same for the listed segments alone (ascending): `terms` holds collisionTerms(waypoints)
  /// for every other segment and gets those segments' terms anew, in segment order, as a full
  /// call would give them. The SQP's models after a step that changed a few segments' sub-step
  /// counts, or after a few pairs joined the model, cost those segments and not the path.
  void refreshCollisionTerms(const Eigen::MatrixXd& waypoints, std::vector<CollisionTerm>& terms,
                             const std::vector<int>& segments, bool with_gradients);
  /// Fixes the sub-step count of every segment (at `factor` × what `waypoints` need, at least
  /// `minimum`) so the collision terms are continuous in x; an empty call unfreezes them.
  void freezeSubsteps(const Eigen::MatrixXd& waypoints, double factor, int minimum);
  void unfreezeSubsteps() { frozen_substeps_.clear(); }
  /// Waypoints 1…k fixed at `path`, and segments 0…k−1 left out of the collision terms: the
  /// way out of the margin for a start inside it (start_escape.hpp), which the planner checks
  /// on its own.
  void fixLeadingSteps(std::vector<Eigen::VectorXd> path) { leading_steps_ = std::move(path); }
  /// Also measures `pair` at every sub-step of `segment`, however far apart, until
  /// clearMeasuredPairs(): the SQP's model of a pair a rejected trial met (sqp_optimizer.cpp).
  /// Returns false when the pair was measured there already.
  bool measurePair(int segment, int pair);
  void clearMeasuredPairs() { measured_pairs_.clear(); }
  /// The segments (ascending) whose own sub-step count at `waypoints` differs from the grid
  /// collisionTerms uses now: the frozen one (none when nothing is frozen).
  std::vector<int> segmentsOffTheGrid(const Eigen::MatrixXd& waypoints) const;
  /// The margin (without buffer) of a pair.
  double margin(int pair) const;

 private:
  const RobotModel& robot_;
  FeatureSet features_;
  Eigen::VectorXd weights_;
  double efficiency_weight_;
  CollisionChecker& checker_;
  TrajectoryKinematics goal_kinematics_;
  PlannerOptions options_;
  Eigen::VectorXd start_;
  PlanningGoal goal_;
  int num_waypoints_;
  int dof_;
  double spacing_;
  Eigen::VectorXd max_step_;
  std::vector<Eigen::MatrixXd> gradients_;
  std::vector<Contact> contacts_;
  /// Appends segment t's terms of `waypoints` at `substeps` sub-steps (collisionTerms' work for
  /// one segment).
  void appendSegmentTerms(int t, const Eigen::MatrixXd& waypoints, int substeps, std::vector<CollisionTerm>& terms,
                          bool with_gradients);
  std::vector<int> frozen_substeps_;
  std::vector<std::vector<int>> measured_pairs_;  // per segment, sorted; empty: none
  std::vector<Eigen::VectorXd> leading_steps_;     // fixLeadingSteps
};

}  // namespace phri
