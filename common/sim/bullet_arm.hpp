#pragma once
/// @file
/// A RobotModel as a Bullet Featherstone articulated body (btMultiBody, double precision).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include <phri/robot/robot_model.hpp>

class btMultiBody;
class btMultiBodyDynamicsWorld;
class btMultiBodyJointLimitConstraint;

namespace phri {

struct BulletArmOptions {
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);  ///< world, m/s²
  /// Viscous joint damping, N·m·s/rad per joint; empty: the URDF's <dynamics damping>.
  Eigen::VectorXd damping;
  /// Coulomb joint friction, N·m per joint; empty: the URDF's <dynamics friction>.
  Eigen::VectorXd friction;
  /// Coulomb friction is smoothed as f·tanh(q̇/ε) so the explicit integrator stays stable; rad/s.
  double friction_smoothing = 0.05;
  /// Enforce URDF position limits with Bullet joint-limit constraints.
  bool joint_limits = true;
};

/// The arm as Bullet simulates it: a fixed-base btMultiBody built from the urdfdom model, one
/// Bullet link per movable joint, links behind fixed joints merged into their parent. Bullet's
/// link frame is the centre of mass with principal axes, so every inertia is diagonalised and
/// every joint offset re-expressed in those frames here.
///
/// Bullet 3.24 does not apply btMultibodyLink's damping or friction and clears joint torques
/// after each step (docs/reference.md, library facts), so step() adds them as joint torques every
/// time; position limits are btMultiBodyJointLimitConstraint. Bullet's own velocity damping of
/// links (0.04 by default) is switched off: only the URDF's joint damping acts.
class BulletArm {
 public:
  /// Throws InputError naming the robot when a joint type is not supported or sizes mismatch.
  BulletArm(const RobotModel& model, const BulletArmOptions& options);
  ~BulletArm();
  BulletArm(const BulletArm&) = delete;
  BulletArm& operator=(const BulletArm&) = delete;

  const RobotModel& model() const { return model_; }
  int dof() const { return model_.dof(); }

  /// Teleports the arm to (`q`, `dq`).
  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& dq);
  Eigen::VectorXd q() const;
  Eigen::VectorXd dq() const;

  /// Adds a wrench for the next step only: `force` (N) applied at `point_world` (m) on URDF link
  /// `link`, plus a pure `torque` (N·m), both world frame. Ignored on the fixed base.
  void addWrench(int link, const Eigen::Vector3d& point_world, const Eigen::Vector3d& force,
                 const Eigen::Vector3d& torque);
  /// Advances by `dt` s with actuator torques `tau` (size dof) plus damping and friction.
  void step(double dt, const Eigen::VectorXd& tau);

  /// World pose of URDF link `link`'s frame, as Bullet has it now.
  Eigen::Isometry3d linkPose(int link) const;

 private:
  const RobotModel& model_;
  BulletArmOptions options_;
  Eigen::VectorXd damping_, friction_;
  // Per URDF link: the Bullet link carrying it (-1: the fixed base) and its frame in that
  // body's Bullet (com, principal) frame.
  std::vector<int> body_of_link_;
  std::vector<Eigen::Isometry3d> link_in_body_;
  std::vector<int> bullet_link_of_q_;
  struct World;
  std::unique_ptr<World> world_;
};

}  // namespace phri
