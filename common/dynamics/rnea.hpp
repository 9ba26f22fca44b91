#pragma once
/// @file
/// Inverse dynamics of a RobotModel by the recursive Newton–Euler algorithm.

#include <Eigen/Core>
#include <vector>

#include <phri/robot/forward_kinematics.hpp>
#include <phri/robot/robot_model.hpp>

namespace phri {

/// Recursive Newton–Euler inverse dynamics (Luh, Walker & Paul 1980; Featherstone,
/// "Rigid Body Dynamics Algorithms", 2008, section 5.3), written in world coordinates: a forward
/// pass propagates link velocities and accelerations from the root, a backward pass accumulates
/// the forces each joint transmits. Gravity enters as an upward acceleration of the root, so
/// `compute(q, 0, 0)` is the gravity torque. Fixed links (tool frames) ride on their parent.
///
/// Exists because Debian's Bullet 3.24 ships without its inverse-dynamics headers; the arm
/// driver needs these torques for gravity compensation and feed-forward.
/// Holds a reference to the model, which must outlive it. Not thread-safe.
class InverseDynamics {
 public:
  /// `gravity` is the world-frame gravitational acceleration, m/s² (default −9.81 ẑ).
  explicit InverseDynamics(const RobotModel& model,
                           const Eigen::Vector3d& gravity = Eigen::Vector3d(0.0, 0.0, -9.81));

  const RobotModel& model() const { return model_; }
  const Eigen::Vector3d& gravity() const { return gravity_; }

  /// τ = M(q)q̈ + C(q, q̇)q̇ + g(q): the joint torques (forces, for prismatic joints) that
  /// produce acceleration `ddq` at state (`q`, `dq`). All vectors have size dof().
  Eigen::VectorXd compute(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, const Eigen::VectorXd& ddq);
  /// g(q): the torques that hold the arm still against gravity.
  Eigen::VectorXd gravityTorque(const Eigen::VectorXd& q);
  /// M(q) by dof() unit-acceleration calls without gravity (for tests and analysis, not hot paths).
  Eigen::MatrixXd massMatrix(const Eigen::VectorXd& q);

 private:
  void run(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, const Eigen::VectorXd& ddq,
           const Eigen::Vector3d& root_acceleration, Eigen::VectorXd& tau);
  // Configuration-only quantities (poses, axes, world inertias), recomputed only when q
  // changes: a control step asks for M(q) (dof passes) and the bias torque at one q.
  void prepare(const Eigen::VectorXd& q);

  const RobotModel& model_;
  Eigen::Vector3d gravity_;
  ForwardKinematics fk_;
  // Per-link scratch, world frame: angular velocity/acceleration, origin acceleration,
  // accumulated force and moment about the link origin.
  std::vector<Eigen::Vector3d> omega_, alpha_, accel_, force_, moment_;
  Eigen::VectorXd prepared_q_;
  std::vector<Eigen::Vector3d> axis_, com_offset_, parent_offset_;  // world: joint axis, origin→com, parent origin→origin
  std::vector<Eigen::Matrix3d> inertia_world_;
};

}  // namespace phri
