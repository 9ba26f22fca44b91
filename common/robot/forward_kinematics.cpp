#include <phri/robot/forward_kinematics.hpp>

#include <cmath>

namespace phri {

ForwardKinematics::ForwardKinematics(const RobotModel& model)
    : model_(model), link_poses_(model.numLinks(), Eigen::Isometry3d::Identity()) {}

void ForwardKinematics::update(const Eigen::Ref<const Eigen::VectorXd>& q) {
  // Links are topologically ordered, so every parent pose is ready before its children.
  const auto& links = model_.links();
  const auto& joints = model_.joints();
  for (int l = 1; l < model_.numLinks(); ++l) {
    const Joint& joint = joints[links[l].parent_joint];
    const Eigen::Isometry3d& parent = link_poses_[joint.parent_link];
    Eigen::Isometry3d pose;
    pose.linear().noalias() = parent.linear() * joint.origin.linear();
    pose.translation().noalias() = parent.linear() * joint.origin.translation();
    pose.translation() += parent.translation();
    pose.makeAffine();
    switch (joint.type) {
      case JointType::kRevolute:
      case JointType::kContinuous:
        if (joint.axis == Eigen::Vector3d::UnitZ()) {
          // The common case (every JACO joint): R·Rz(q) mixes the first two columns only.
          const double c = std::cos(q[joint.q_index]), s = std::sin(q[joint.q_index]);
          const Eigen::Vector3d x = pose.linear().col(0), y = pose.linear().col(1);
          pose.linear().col(0) = c * x + s * y;
          pose.linear().col(1) = c * y - s * x;
        } else {
          pose.linear() = pose.linear() * Eigen::AngleAxisd(q[joint.q_index], joint.axis).toRotationMatrix();
        }
        break;
      case JointType::kPrismatic:
        pose.translation() += pose.linear() * (joint.axis * q[joint.q_index]);
        break;
      case JointType::kFixed:
        break;
    }
    link_poses_[l] = pose;
  }
}

void ForwardKinematics::pointJacobian(int link, const Eigen::Vector3d& point_in_link,
                                      Jacobian& jacobian) const {
  worldPointJacobian(link, link_poses_[link] * point_in_link, jacobian);
}

void ForwardKinematics::worldPointJacobian(int link, const Eigen::Vector3d& point_world,
                                           Jacobian& jacobian) const {
  jacobian.setZero(6, model_.dof());
  for (int qi : model_.movableAncestors(link)) {
    const Joint& joint = model_.movableJoint(qi);
    // The child frame rotates about (or slides along) the axis, which it leaves unchanged.
    const Eigen::Isometry3d& frame = link_poses_[joint.child_link];
    const Eigen::Vector3d axis = frame.linear() * joint.axis;
    if (joint.type == JointType::kPrismatic) {
      jacobian.col(qi).head<3>() = axis;
    } else {
      jacobian.col(qi).head<3>() = axis.cross(point_world - frame.translation());
      jacobian.col(qi).tail<3>() = axis;
    }
  }
}

}  // namespace phri
