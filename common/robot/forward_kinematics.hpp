#pragma once
/// @file
/// Forward kinematics and geometric Jacobians of a RobotModel.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include <phri/robot/robot_model.hpp>

namespace phri {

/// 6×dof geometric Jacobian: rows 0–2 the linear velocity of a point, rows 3–5 the angular
/// velocity of its link, both in the world (root) frame.
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// World poses of every link for one configuration, and Jacobians from them.
/// Holds a reference to the model, which must outlive it. Not thread-safe; use one per thread.
class ForwardKinematics {
 public:
  explicit ForwardKinematics(const RobotModel& model);

  /// Computes every link pose for configuration `q` (size dof(); order of movableJointNames()).
  void update(const Eigen::Ref<const Eigen::VectorXd>& q);

  const RobotModel& model() const { return model_; }
  /// World pose of link `link` from the last update().
  const Eigen::Isometry3d& linkPose(int link) const { return link_poses_[link]; }

  /// Geometric Jacobian of the point `point_in_link` (link frame) on `link`, into `jacobian`
  /// (resized to 6×dof; columns of joints that do not move the link are zero).
  void pointJacobian(int link, const Eigen::Vector3d& point_in_link, Jacobian& jacobian) const;
  /// The same for a point given in world coordinates, rigidly attached to `link`.
  void worldPointJacobian(int link, const Eigen::Vector3d& point_world, Jacobian& jacobian) const;

 private:
  const RobotModel& model_;
  std::vector<Eigen::Isometry3d> link_poses_;
};

}  // namespace phri
