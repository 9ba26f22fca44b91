#pragma once
/// @file
/// Trajectory deformation by a physical push (Dragan et al. 2015; Bajcsy et al. 2017, used as
/// ξ_H = ξ_R + μA⁻¹U_H in Bobu et al. 2018, Method).

#include <Eigen/Core>
#include <optional>

#include <phri/trajectory/trajectory.hpp>

namespace phri {

/// Deforms the n waypoints after the push time by μ·H·u_H[j] on each joint j, where H is the
/// first column of R⁻¹ (R = AᵀA, A the (n+2)×n second-difference matrix) scaled to norm √n.
/// The shape is a smooth bump that minimises acceleration while moving the first waypoint.
///
/// Near the end: a push with fewer than n waypoints left after it deforms nothing, and
/// windowStart() says so with std::nullopt (as the authors' code; the goal is never squeezed).
class TrajectoryDeformation {
 public:
  /// `window` n >= 1 waypoints; `mu` the gain (its sign follows the torque convention: with
  /// Kinova's sign, −0.01 moves the arm the way it is pushed).
  TrajectoryDeformation(int window, double mu);

  int window() const { return static_cast<int>(shape_.size()); }
  double mu() const { return mu_; }
  /// H, length n, ‖H‖ = √n.
  const Eigen::VectorXd& shape() const { return shape_; }

  /// First deformed waypoint for a push at trajectory time t: the first waypoint strictly
  /// after t. std::nullopt when fewer than n waypoints remain.
  std::optional<int> windowStart(const Trajectory& trajectory, double t) const;

  /// waypoints[start + k, j] += μ·H[k]·u[j] for k < n. Requires start + n <= rows.
  void apply(Eigen::MatrixXd& waypoints, int start, const Eigen::VectorXd& u) const;

  /// The deformed trajectory ξ_H, or std::nullopt near the end (see class comment).
  std::optional<Trajectory> deform(const Trajectory& trajectory, double t, const Eigen::VectorXd& u) const;

 private:
  Eigen::VectorXd shape_;
  double mu_;
};

}  // namespace phri
