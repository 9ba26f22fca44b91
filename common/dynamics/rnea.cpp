#include <phri/dynamics/rnea.hpp>

namespace phri {

InverseDynamics::InverseDynamics(const RobotModel& model, const Eigen::Vector3d& gravity)
    : model_(model), gravity_(gravity), fk_(model) {
  const size_t n = static_cast<size_t>(model.numLinks());
  omega_.resize(n);
  alpha_.resize(n);
  accel_.resize(n);
  force_.resize(n);
  moment_.resize(n);
}

Eigen::VectorXd InverseDynamics::compute(const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                                         const Eigen::VectorXd& ddq) {
  Eigen::VectorXd tau(model_.dof());
  run(q, dq, ddq, -gravity_, tau);
  return tau;
}

Eigen::VectorXd InverseDynamics::gravityTorque(const Eigen::VectorXd& q) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model_.dof());
  return compute(q, zero, zero);
}

Eigen::MatrixXd InverseDynamics::massMatrix(const Eigen::VectorXd& q) {
  const int n = model_.dof();
  Eigen::MatrixXd m(n, n);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd tau(n);
  for (int j = 0; j < n; ++j) {
    run(q, zero, Eigen::VectorXd::Unit(n, j), Eigen::Vector3d::Zero(), tau);
    m.col(j) = tau;
  }
  return m;
}

void InverseDynamics::prepare(const Eigen::VectorXd& q) {
  if (prepared_q_.size() == q.size() && prepared_q_ == q) return;
  fk_.update(q);
  const int num_links = model_.numLinks();
  axis_.resize(num_links);
  com_offset_.resize(num_links);
  parent_offset_.resize(num_links);
  inertia_world_.resize(num_links);
  for (int l = 0; l < num_links; ++l) {
    const Link& link = model_.link(l);
    const Eigen::Isometry3d& pose = fk_.linkPose(l);
    axis_[l].setZero();
    parent_offset_[l].setZero();
    if (link.parent_joint >= 0) {
      const Joint& joint = model_.joint(link.parent_joint);
      // The axis is fixed in the child frame (rotation about it leaves it unchanged).
      axis_[l] = pose.linear() * joint.axis;
      parent_offset_[l] = pose.translation() - fk_.linkPose(joint.parent_link).translation();
    }
    com_offset_[l] = pose.linear() * link.inertia.com;
    inertia_world_[l] = pose.linear() * link.inertia.rotational * pose.linear().transpose();
  }
  prepared_q_ = q;
}

void InverseDynamics::run(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, const Eigen::VectorXd& ddq,
                          const Eigen::Vector3d& root_acceleration, Eigen::VectorXd& tau) {
  prepare(q);
  const int num_links = model_.numLinks();
  // Forward pass: links are stored parents first.
  for (int l = 0; l < num_links; ++l) {
    const Link& link = model_.link(l);
    if (link.parent_joint < 0) {
      omega_[l].setZero();
      alpha_[l].setZero();
      accel_[l] = root_acceleration;
    } else {
      const Joint& joint = model_.joint(link.parent_joint);
      const int p = joint.parent_link;
      const Eigen::Vector3d& r = parent_offset_[l];
      const Eigen::Vector3d& wp = omega_[p];
      omega_[l] = wp;
      alpha_[l] = alpha_[p];
      accel_[l] = accel_[p] + alpha_[p].cross(r) + wp.cross(wp.cross(r));
      if (joint.q_index >= 0) {
        const Eigen::Vector3d& z = axis_[l];
        const double v = dq[joint.q_index], a = ddq[joint.q_index];
        if (joint.type == JointType::kPrismatic) {
          accel_[l] += z * a + 2.0 * wp.cross(z * v);
        } else {
          omega_[l] += z * v;
          alpha_[l] += z * a + wp.cross(z * v);
        }
      }
    }
    // Newton and Euler equations of the link about its centre of mass.
    const Eigen::Vector3d& c = com_offset_[l];  // origin → com, world
    const Eigen::Vector3d& w = omega_[l];
    const Eigen::Vector3d a_com = accel_[l] + alpha_[l].cross(c) + w.cross(w.cross(c));
    const Eigen::Matrix3d& inertia = inertia_world_[l];
    force_[l] = link.inertia.mass * a_com;
    moment_[l] = inertia * alpha_[l] + w.cross(inertia * w) + c.cross(force_[l]);
  }
  // Backward pass: each link passes what it transmits to its parent.
  for (int l = num_links - 1; l >= 0; --l) {
    const Link& link = model_.link(l);
    if (link.parent_joint < 0) continue;
    const Joint& joint = model_.joint(link.parent_joint);
    if (joint.q_index >= 0) {
      const Eigen::Vector3d& z = axis_[l];
      tau[joint.q_index] = joint.type == JointType::kPrismatic ? z.dot(force_[l]) : z.dot(moment_[l]);
    }
    const int p = joint.parent_link;
    force_[p] += force_[l];
    moment_[p] += moment_[l] + parent_offset_[l].cross(force_[l]);
  }
}

}  // namespace phri
