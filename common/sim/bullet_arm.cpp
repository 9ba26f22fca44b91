#include <phri/sim/bullet_arm.hpp>

#include <btBulletDynamicsCommon.h>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLink.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <Eigen/Eigenvalues>
#include <cmath>

#include <phri/util/error.hpp>

namespace phri {
namespace {

btVector3 toBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d fromBt(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
btQuaternion toBtQuat(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}

// Mass, centre of mass and rotational inertia (about the com) of rigidly joined links, in the
// frame of the first.
struct BodyInertia {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotational = Eigen::Matrix3d::Zero();
};

BodyInertia combine(const BodyInertia& a, const BodyInertia& b) {
  BodyInertia out;
  out.mass = a.mass + b.mass;
  if (out.mass <= 0.0) return out;
  out.com = (a.mass * a.com + b.mass * b.com) / out.mass;
  const auto shifted = [&](const BodyInertia& x) {  // parallel-axis theorem
    const Eigen::Vector3d d = x.com - out.com;
    return Eigen::Matrix3d(x.rotational + x.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  out.rotational = shifted(a) + shifted(b);
  return out;
}

}  // namespace

struct BulletArm::World {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;
  // Bullet's island manager hands constraints to the solver only for bodies that have
  // colliders, so every link gets a tiny sphere that collides with nothing (mask 0).
  btSphereShape tag_shape{0.001};
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  ~World() {
    for (auto& limit : limits) world.removeMultiBodyConstraint(limit.get());
    for (auto& collider : colliders) world.removeCollisionObject(collider.get());
    if (body) world.removeMultiBody(body.get());
  }
};

BulletArm::BulletArm(const RobotModel& model, const BulletArmOptions& options)
    : model_(model), options_(options), world_(std::make_unique<World>()) {
  const int n = model.dof();
  damping_ = options.damping.size() ? options.damping : Eigen::VectorXd(n);
  friction_ = options.friction.size() ? options.friction : Eigen::VectorXd(n);
  if (damping_.size() != n || friction_.size() != n) {
    throw InputError(model.name(), "joint damping and friction need " + std::to_string(n) + " values");
  }
  for (int i = 0; i < n; ++i) {
    if (!options.damping.size()) damping_[i] = model.movableJoint(i).damping;
    if (!options.friction.size()) friction_[i] = model.movableJoint(i).friction;
  }

  // Group links into bodies: a movable joint starts a body, a fixed joint extends its parent's.
  const int num_links = model.numLinks();
  body_of_link_.assign(num_links, -1);
  std::vector<Eigen::Isometry3d> link_in_head(num_links, Eigen::Isometry3d::Identity());
  std::vector<int> head_of_body;       // URDF link that starts each Bullet link
  std::vector<BodyInertia> inertia_of_body;
  BodyInertia base_inertia;
  for (int l = 0; l < num_links; ++l) {
    const Link& link = model.link(l);
    if (link.parent_joint >= 0) {
      const Joint& joint = model.joint(link.parent_joint);
      if (joint.type == JointType::kFixed) {
        body_of_link_[l] = body_of_link_[joint.parent_link];
        link_in_head[l] = link_in_head[joint.parent_link] * joint.origin;
      } else {
        body_of_link_[l] = static_cast<int>(head_of_body.size());
        head_of_body.push_back(l);
        inertia_of_body.emplace_back();
      }
    }
    BodyInertia part;
    part.mass = link.inertia.mass;
    part.com = link_in_head[l] * link.inertia.com;
    part.rotational = link_in_head[l].linear() * link.inertia.rotational * link_in_head[l].linear().transpose();
    BodyInertia& target = body_of_link_[l] < 0 ? base_inertia : inertia_of_body[body_of_link_[l]];
    target = combine(target, part);
  }

  // Bullet's link frame: at the centre of mass, along the principal axes.
  const int num_bodies = static_cast<int>(head_of_body.size());
  std::vector<Eigen::Isometry3d> bullet_in_head(num_bodies, Eigen::Isometry3d::Identity());
  std::vector<Eigen::Vector3d> principal(num_bodies);
  for (int b = 0; b < num_bodies; ++b) {
    BodyInertia& in = inertia_of_body[b];
    if (in.mass <= 0.0) {  // Bullet needs mass; a massless link gets a negligible one
      in.mass = 1e-6;
      in.rotational = 1e-9 * Eigen::Matrix3d::Identity();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(in.rotational);
    Eigen::Matrix3d v = eig.eigenvectors();
    if (v.determinant() < 0) v.col(2) = -v.col(2);
    bullet_in_head[b].linear() = v;
    bullet_in_head[b].translation() = in.com;
    principal[b] = eig.eigenvalues().cwiseMax(1e-9);
  }

  world_->world.setGravity(toBt(options.gravity));
  world_->body = std::make_unique<btMultiBody>(num_bodies, std::max(base_inertia.mass, 1e-3),
                                               btVector3(1e-3, 1e-3, 1e-3), true, false);
  btMultiBody* mb = world_->body.get();
  mb->setBaseWorldTransform(btTransform::getIdentity());
  bullet_link_of_q_.assign(n, -1);
  for (int b = 0; b < num_bodies; ++b) {
    const Link& head = model.link(head_of_body[b]);
    const Joint& joint = model.joint(head.parent_joint);
    const int parent_body = body_of_link_[joint.parent_link];
    const Eigen::Isometry3d parent_bullet_in_head =
        parent_body < 0 ? Eigen::Isometry3d::Identity() : bullet_in_head[parent_body];
    // This body's head frame at q = 0, in the parent body's Bullet frame.
    const Eigen::Isometry3d joint_in_parent =
        parent_bullet_in_head.inverse() * link_in_head[joint.parent_link] * joint.origin;
    const Eigen::Matrix3d v = bullet_in_head[b].linear();
    const Eigen::Matrix3d rot_parent_from_this = joint_in_parent.linear() * v;
    const btQuaternion rot_parent_to_this = toBtQuat(rot_parent_from_this.transpose());
    const btVector3 axis = toBt(v.transpose() * joint.axis);
    const btVector3 parent_com_to_pivot = toBt(joint_in_parent.translation());
    const btVector3 pivot_to_com = toBt(v.transpose() * bullet_in_head[b].translation());
    const btVector3 inertia = toBt(principal[b]);
    const double mass = inertia_of_body[b].mass;
    if (joint.type == JointType::kPrismatic) {
      mb->setupPrismatic(b, mass, inertia, parent_body, rot_parent_to_this, axis, parent_com_to_pivot, pivot_to_com, true);
    } else {
      mb->setupRevolute(b, mass, inertia, parent_body, rot_parent_to_this, axis, parent_com_to_pivot, pivot_to_com, true);
    }
    bullet_link_of_q_[joint.q_index] = b;
  }
  mb->finalizeMultiDof();
  // Only the joint damping of the URDF acts, and the arm never sleeps.
  mb->setLinearDamping(0.0);
  mb->setAngularDamping(0.0);
  mb->setHasSelfCollision(false);
  mb->setCanSleep(false);
  world_->world.addMultiBody(mb);
  for (int b = -1; b < num_bodies; ++b) {
    world_->colliders.push_back(std::make_unique<btMultiBodyLinkCollider>(mb, b));
    btMultiBodyLinkCollider* collider = world_->colliders.back().get();
    collider->setCollisionShape(&world_->tag_shape);
    world_->world.addCollisionObject(collider, 0, 0);
    if (b < 0) {
      mb->setBaseCollider(collider);
    } else {
      mb->getLink(b).m_collider = collider;
    }
  }
  if (options.joint_limits) {
    for (int i = 0; i < n; ++i) {
      const JointLimits& limits = model.movableJoint(i).limits;
      if (!limits.has_position_limits) continue;
      world_->limits.push_back(std::make_unique<btMultiBodyJointLimitConstraint>(
          mb, bullet_link_of_q_[i], limits.lower, limits.upper));
      world_->world.addMultiBodyConstraint(world_->limits.back().get());
    }
  }

  link_in_body_.resize(num_links);
  for (int l = 0; l < num_links; ++l) {
    const int b = body_of_link_[l];
    link_in_body_[l] = (b < 0 ? Eigen::Isometry3d::Identity() : bullet_in_head[b].inverse()) * link_in_head[l];
  }
  setState(Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n));
}

BulletArm::~BulletArm() = default;

void BulletArm::setState(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  btMultiBody* mb = world_->body.get();
  for (int i = 0; i < dof(); ++i) {
    mb->setJointPos(bullet_link_of_q_[i], q[i]);
    mb->setJointVel(bullet_link_of_q_[i], dq[i]);
  }
}

Eigen::VectorXd BulletArm::q() const {
  Eigen::VectorXd out(dof());
  for (int i = 0; i < dof(); ++i) out[i] = world_->body->getJointPos(bullet_link_of_q_[i]);
  return out;
}

Eigen::VectorXd BulletArm::dq() const {
  Eigen::VectorXd out(dof());
  for (int i = 0; i < dof(); ++i) out[i] = world_->body->getJointVel(bullet_link_of_q_[i]);
  return out;
}

void BulletArm::addWrench(int link, const Eigen::Vector3d& point_world, const Eigen::Vector3d& force,
                          const Eigen::Vector3d& torque) {
  const int b = body_of_link_.at(link);
  if (b < 0) return;
  btMultiBody* mb = world_->body.get();
  // Bullet applies link forces at the centre of mass: move the force there.
  const Eigen::Vector3d com = fromBt(mb->localPosToWorld(b, btVector3(0, 0, 0)));
  mb->addLinkForce(b, toBt(force));
  mb->addLinkTorque(b, toBt(torque + (point_world - com).cross(force)));
}

void BulletArm::step(double dt, const Eigen::VectorXd& tau) {
  btMultiBody* mb = world_->body.get();
  for (int i = 0; i < dof(); ++i) {
    const int b = bullet_link_of_q_[i];
    const double v = mb->getJointVel(b);
    const double passive = -damping_[i] * v - friction_[i] * std::tanh(v / options_.friction_smoothing);
    mb->addJointTorque(b, tau[i] + passive);
  }
  world_->world.stepSimulation(dt, 0, dt);
}

Eigen::Isometry3d BulletArm::linkPose(int link) const {
  const int b = body_of_link_.at(link);
  if (b < 0) return link_in_body_[link];
  const btMultiBody* mb = world_->body.get();
  Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
  body.translation() = fromBt(mb->localPosToWorld(b, btVector3(0, 0, 0)));
  for (int c = 0; c < 3; ++c) {
    body.linear().col(c) = fromBt(mb->localDirToWorld(b, toBt(Eigen::Vector3d(Eigen::Vector3d::Unit(c)))));
  }
  return body * link_in_body_[link];
}

}  // namespace phri
