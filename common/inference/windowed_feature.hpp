#pragma once
/// @file
/// One feature as a function of a push u: Φ_i(ξ_R + μ·H·uᵀ), evaluated only on the segments the
/// deformation window touches (the rest of Φ_i does not depend on u).

#include <Eigen/Core>

#include <phri/features/feature.hpp>
#include <phri/trajectory/deformation.hpp>

namespace phri {

class WindowedFeature {
 public:
  /// `plan` is ξ_R (waypoints × joints); the window starts at waypoint `start`.
  /// All references must outlive this object.
  WindowedFeature(const Feature& feature, TrajectoryKinematics& kinematics, const Eigen::MatrixXd& plan,
                  int start, const TrajectoryDeformation& deformation);

  /// Φ_i over the touched segments for the push u.
  double value(const Eigen::VectorXd& u);
  /// The same, and dΦ_i/du into `gradient` (size dof).
  double value(const Eigen::VectorXd& u, Eigen::VectorXd& gradient);

  int dof() const { return static_cast<int>(plan_.cols()); }

 private:
  double evaluate(const Eigen::VectorXd& u, Eigen::VectorXd* gradient);

  const Feature& feature_;
  TrajectoryKinematics& kinematics_;
  const Eigen::MatrixXd& plan_;
  const TrajectoryDeformation& deformation_;
  int start_;
  int first_segment_;
  int last_segment_;
  Eigen::MatrixXd deformed_;
  Eigen::MatrixXd waypoint_gradient_;
};

}  // namespace phri
