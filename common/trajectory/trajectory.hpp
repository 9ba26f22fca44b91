#pragma once
/// @file
/// A timed joint-space trajectory: waypoints at strictly increasing times, linear in between.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace phri {

struct Trajectory {
  std::vector<std::string> joint_names;
  Eigen::VectorXd times;      ///< s, strictly increasing, one per waypoint
  Eigen::MatrixXd waypoints;  ///< rows = waypoints, columns = joints, rad (m)

  int numWaypoints() const { return static_cast<int>(waypoints.rows()); }
  int dof() const { return static_cast<int>(waypoints.cols()); }
  double duration() const { return times.size() ? times[times.size() - 1] - times[0] : 0.0; }

  /// Throws InputError (naming `source`) unless sizes agree, there are at least two waypoints,
  /// times strictly increase and every number is finite.
  void validate(const std::string& source) const;
  /// Linear interpolation at time t, held at the ends outside [times.front, times.back].
  Eigen::VectorXd positionAt(double t) const;
  /// Joint velocity of the segment containing t (zero outside the trajectory).
  Eigen::VectorXd velocityAt(double t) const;
  /// Index of the first waypoint whose time is strictly after t (numWaypoints() if none).
  int firstWaypointAfter(double t) const;
  /// The last waypoint (empty for a trajectory without waypoints).
  Eigen::VectorXd goal() const;

  /// Straight line in joint space from `start` to `goal` over `duration` s, one waypoint every
  /// `spacing` s (the last one at `duration`).
  static Trajectory straightLine(const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                                 double duration, double spacing,
                                 std::vector<std::string> joint_names = {});
};

/// rad: goals that differ by no more than this in every joint are one task's (replans keep the
/// goal; another task moves it). The simulated person and the relevance filter share the rule.
constexpr double kSameGoalTolerance = 1e-6;

/// Two goals of one task: same size and within kSameGoalTolerance in every joint.
bool sameGoal(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

}  // namespace phri
