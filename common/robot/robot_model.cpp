#include <phri/robot/robot_model.hpp>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <sstream>

#include <phri/util/error.hpp>

namespace phri {
namespace {

/// Captures urdfdom's console_bridge messages so a parse failure can say why in one line.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;
};

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d result = Eigen::Isometry3d::Identity();
  result.translation() << pose.position.x, pose.position.y, pose.position.z;
  result.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  return result;
}

JointType toJointType(int urdf_type, const std::string& source, const std::string& joint) {
  switch (urdf_type) {
    case urdf::Joint::REVOLUTE: return JointType::kRevolute;
    case urdf::Joint::CONTINUOUS: return JointType::kContinuous;
    case urdf::Joint::PRISMATIC: return JointType::kPrismatic;
    case urdf::Joint::FIXED: return JointType::kFixed;
    default:
      throw InputError(source, "joint '" + joint +
                                   "' has an unsupported type (only revolute, continuous, "
                                   "prismatic and fixed joints are supported)");
  }
}

CollisionShape toCollisionShape(const urdf::Collision& collision, const std::string& source,
                                const std::string& link) {
  CollisionShape shape;
  shape.origin = toIsometry(collision.origin);
  if (!collision.geometry) throw InputError(source, "link '" + link + "' has a collision without geometry");
  switch (collision.geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(*collision.geometry);
      shape.kind = CollisionShape::Kind::kBox;
      shape.box_size << box.dim.x, box.dim.y, box.dim.z;
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(*collision.geometry);
      shape.kind = CollisionShape::Kind::kCylinder;
      shape.radius = cylinder.radius;
      shape.length = cylinder.length;
      break;
    }
    case urdf::Geometry::SPHERE: {
      shape.kind = CollisionShape::Kind::kSphere;
      shape.radius = static_cast<const urdf::Sphere&>(*collision.geometry).radius;
      break;
    }
    default:
      throw InputError(source, "link '" + link +
                                   "' has a mesh collision shape; only box, cylinder and sphere "
                                   "are supported");
  }
  return shape;
}

bool finite(const Eigen::Isometry3d& pose) { return pose.matrix().allFinite(); }

}  // namespace

RobotModel RobotModel::fromUrdfFile(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw InputError(path, "cannot open URDF file");
  std::stringstream text;
  text << file.rdbuf();
  return fromUrdfString(text.str(), path);
}

RobotModel RobotModel::fromUrdfString(const std::string& xml, const std::string& source) {
  urdf::ModelInterfaceSharedPtr urdf_model;
  {
    // console_bridge's handler is process-global: serialise parses that swap it.
    static std::mutex parse_mutex;
    std::lock_guard<std::mutex> lock(parse_mutex);
    CapturingOutputHandler handler;
    console_bridge::useOutputHandler(&handler);
    urdf_model = urdf::parseURDF(xml);
    console_bridge::restorePreviousOutputHandler();
    if (!urdf_model) {
      throw InputError(source, "malformed URDF" +
                                   (handler.first_error.empty() ? std::string()
                                                                : " (" + handler.first_error + ")"));
    }
  }
  if (!urdf_model->getRoot()) throw InputError(source, "URDF has no root link");

  RobotModel model;
  model.name_ = urdf_model->getName();

  // Depth-first from the root: parents before children, movable joints in chain order.
  std::function<void(const urdf::Link&, int)> visit = [&](const urdf::Link& urdf_link, int parent_joint) {
    const int link_index = static_cast<int>(model.links_.size());
    Link link;
    link.name = urdf_link.name;
    link.parent_joint = parent_joint;
    if (urdf_link.inertial) {
      const auto& in = *urdf_link.inertial;
      link.inertia.mass = in.mass;
      const Eigen::Isometry3d frame = toIsometry(in.origin);
      link.inertia.com = frame.translation();
      Eigen::Matrix3d inertia;
      inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      link.inertia.rotational = frame.linear() * inertia * frame.linear().transpose();
      if (!(in.mass >= 0.0) || !std::isfinite(in.mass) || !inertia.allFinite()) {
        throw InputError(source, "link '" + link.name + "' has a negative or non-finite inertia");
      }
    }
    for (const auto& collision : urdf_link.collision_array) {
      if (collision) link.collisions.push_back(toCollisionShape(*collision, source, link.name));
    }
    model.links_.push_back(std::move(link));

    // Children: sorted by name so the order does not depend on urdfdom's containers.
    std::vector<urdf::LinkConstSharedPtr> children(urdf_link.child_links.begin(),
                                                   urdf_link.child_links.end());
    std::sort(children.begin(), children.end(),
              [](const auto& a, const auto& b) { return a->name < b->name; });
    for (const auto& child : children) {
      const urdf::Joint& uj = *child->parent_joint;
      Joint joint;
      joint.name = uj.name;
      joint.type = toJointType(uj.type, source, uj.name);
      joint.parent_link = link_index;
      joint.origin = toIsometry(uj.parent_to_joint_origin_transform);
      if (!finite(joint.origin)) throw InputError(source, "joint '" + uj.name + "' has a non-finite origin");
      if (joint.type != JointType::kFixed) {
        Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
        if (!axis.allFinite() || axis.norm() < 1e-9) {
          throw InputError(source, "joint '" + uj.name + "' has a zero or non-finite axis");
        }
        joint.axis = axis.normalized();
        joint.q_index = static_cast<int>(model.movable_joints_.size());
        model.movable_joints_.push_back(static_cast<int>(model.joints_.size()));
      }
      if (uj.limits) {
        joint.limits.velocity = uj.limits->velocity;
        joint.limits.effort = uj.limits->effort;
        if (joint.type == JointType::kRevolute || joint.type == JointType::kPrismatic) {
          joint.limits.has_position_limits = true;
          joint.limits.lower = uj.limits->lower;
          joint.limits.upper = uj.limits->upper;
          if (!(joint.limits.lower <= joint.limits.upper)) {
            throw InputError(source, "joint '" + uj.name + "' has lower limit above upper limit");
          }
        }
      } else if (joint.type == JointType::kRevolute || joint.type == JointType::kPrismatic) {
        throw InputError(source, "joint '" + uj.name + "' needs a <limit> element");
      }
      if (uj.dynamics) {
        joint.damping = uj.dynamics->damping;
        joint.friction = uj.dynamics->friction;
      }
      const int joint_index = static_cast<int>(model.joints_.size());
      joint.child_link = static_cast<int>(model.links_.size());
      model.joints_.push_back(joint);
      visit(*child, joint_index);
    }
  };
  visit(*urdf_model->getRoot(), -1);

  // Movable ancestors per link, and the serial-chain check: every movable joint must be an
  // ancestor of the last one.
  model.movable_ancestors_.resize(model.links_.size());
  for (int l = 0; l < model.numLinks(); ++l) {
    const int parent_joint = model.links_[l].parent_joint;
    if (parent_joint < 0) continue;
    const Joint& joint = model.joints_[parent_joint];
    model.movable_ancestors_[l] = model.movable_ancestors_[joint.parent_link];
    if (joint.q_index >= 0) model.movable_ancestors_[l].push_back(joint.q_index);
  }
  if (model.dof() > 0) {
    const int tip = model.joints_[model.movable_joints_.back()].child_link;
    if (static_cast<int>(model.movable_ancestors_[tip].size()) != model.dof()) {
      throw InputError(source, "movable joints do not form a single serial chain");
    }
  }
  return model;
}

std::vector<std::string> RobotModel::movableJointNames() const {
  std::vector<std::string> names;
  for (int j : movable_joints_) names.push_back(joints_[j].name);
  return names;
}

Eigen::VectorXd RobotModel::clampToPositionLimits(Eigen::VectorXd q) const {
  for (int j = 0; j < dof() && j < q.size(); ++j) q[j] = movableJoint(j).limits.clamp(q[j]);
  return q;
}

int RobotModel::findLink(const std::string& name) const {
  for (int i = 0; i < numLinks(); ++i) {
    if (links_[i].name == name) return i;
  }
  return -1;
}

int RobotModel::linkIndex(const std::string& name) const {
  const int index = findLink(name);
  if (index < 0) throw InputError("robot '" + name_ + "'", "has no link named '" + name + "'");
  return index;
}

bool RobotModel::adjacent(int a, int b) const {
  const auto parent_of = [&](int l) {
    const int j = links_.at(l).parent_joint;
    return j < 0 ? -1 : joints_[j].parent_link;
  };
  return parent_of(a) == b || parent_of(b) == a;
}

}  // namespace phri
