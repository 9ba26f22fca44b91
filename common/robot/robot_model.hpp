#pragma once
/// @file
/// A serial-chain robot as described by a URDF: joints, limits, inertias and collision shapes.
/// Pure description; kinematics lives in forward_kinematics.hpp (model/data split as in Pinocchio).

#include <Eigen/Geometry>
#include <algorithm>
#include <string>
#include <vector>

namespace phri {

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };

struct JointLimits {
  bool has_position_limits = false;  ///< false for continuous joints
  double lower = 0.0;                ///< rad (m)
  double upper = 0.0;                ///< rad (m)
  double velocity = 0.0;             ///< rad/s (m/s); 0 when the URDF gives none
  double effort = 0.0;               ///< N·m (N); 0 when the URDF gives none
  /// `position` moved inside [lower, upper]; unchanged for a joint without position limits.
  double clamp(double position) const { return has_position_limits ? std::clamp(position, lower, upper) : position; }
};

/// A primitive collision shape attached to a link. Meshes are not supported.
struct CollisionShape {
  enum class Kind { kBox, kCylinder, kSphere };
  Kind kind = Kind::kSphere;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< in the link frame
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();         ///< full side lengths, m
  double radius = 0.0;                                        ///< cylinder, sphere, m
  double length = 0.0;                                        ///< cylinder along its z, m
};

struct Inertia {
  double mass = 0.0;                                        ///< kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();            ///< centre of mass in the link frame, m
  Eigen::Matrix3d rotational = Eigen::Matrix3d::Zero();     ///< about the com, link axes, kg·m²
};

struct Link {
  std::string name;
  int parent_joint = -1;  ///< index into RobotModel::joints(); -1 for the root
  Inertia inertia;
  std::vector<CollisionShape> collisions;
};

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< child frame in parent at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           ///< unit, in the joint frame
  int q_index = -1;     ///< position in the configuration vector; -1 for fixed joints
  JointLimits limits;
  double damping = 0.0;   ///< URDF <dynamics damping>, N·m·s/rad
  double friction = 0.0;  ///< URDF <dynamics friction>, N·m
};

/// A robot whose movable joints form one chain from the root link. Links are stored in
/// topological order (every parent before its children); branches of fixed joints only
/// (tool frames, sensors) are allowed. Configuration vectors list the movable joints from the
/// root outwards.
class RobotModel {
 public:
  /// Parses a URDF file. Throws InputError naming the file on any problem.
  static RobotModel fromUrdfFile(const std::string& path);
  /// Parses URDF text; `source` names it in error messages.
  static RobotModel fromUrdfString(const std::string& xml, const std::string& source);

  const std::string& name() const { return name_; }
  int numLinks() const { return static_cast<int>(links_.size()); }
  int numJoints() const { return static_cast<int>(joints_.size()); }
  /// Degrees of freedom: the number of movable joints.
  int dof() const { return static_cast<int>(movable_joints_.size()); }

  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  const Link& link(int index) const { return links_.at(index); }
  const Joint& joint(int index) const { return joints_.at(index); }
  /// The movable joint that drives configuration coordinate `q_index`.
  const Joint& movableJoint(int q_index) const { return joints_.at(movable_joints_.at(q_index)); }
  /// Names of the movable joints, in configuration order.
  std::vector<std::string> movableJointNames() const;
  /// `q` with each joint moved inside its position limits (JointLimits::clamp).
  Eigen::VectorXd clampToPositionLimits(Eigen::VectorXd q) const;

  /// Index of the link called `name`, or -1.
  int findLink(const std::string& name) const;
  /// Index of the link called `name`; throws InputError naming the robot when there is none.
  int linkIndex(const std::string& name) const;
  /// Configuration indices of the movable joints between the root and `link`, root first.
  const std::vector<int>& movableAncestors(int link) const { return movable_ancestors_.at(link); }
  /// True when links `a` and `b` are joined by one joint (adjacent links touch by design).
  bool adjacent(int a, int b) const;

 private:
  std::string name_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> movable_joints_;                  // joint index per q_index
  std::vector<std::vector<int>> movable_ancestors_;  // per link
};

}  // namespace phri
