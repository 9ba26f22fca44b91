#include <phri/driver/arm_controller.hpp>

#include <fmt/format.h>

#include <cmath>

#include <phri/util/error.hpp>

namespace phri {

void defaultGains(const RobotModel& model, Eigen::VectorXd& stiffness, Eigen::VectorXd& damping) {
  const int n = model.dof();
  stiffness.resize(n);
  damping.resize(n);
  // Shoulder/elbow joints carry the arm; the last three only the hand (JACO layout). Other
  // robots get the shoulder values on their first four joints and the wrist values after.
  for (int i = 0; i < n; ++i) {
    const bool wrist = i >= 4;
    stiffness[i] = wrist ? 30.0 : 120.0;
    damping[i] = wrist ? 0.6 : 8.0;
  }
}

ArmController::ArmController(const RobotModel& model, ArmControllerConfig config, EventLog log)
    : model_(model), config_(std::move(config)), log_(std::move(log)), dynamics_(model, config_.gravity) {
  const int n = model.dof();
  Eigen::VectorXd k, d;
  defaultGains(model, k, d);
  if (!config_.stiffness.size()) config_.stiffness = k;
  if (!config_.damping.size()) config_.damping = d;
  if (config_.stiffness.size() != n || config_.damping.size() != n) {
    throw InputError("arm controller", fmt::format("stiffness and damping need {} values", n));
  }
  reset(0, Eigen::VectorXd::Zero(n));
}

void ArmController::reset(int64_t utime, const Eigen::VectorXd& q) {
  mode_ = ArmMode::kIdle;
  plan_ = TimedPlan{};
  last_alive_ = utime;
  q_hold_ = q;
  q_desired_ = q;
}

std::optional<std::string> ArmController::checkPlan(const TimedPlan& plan, int64_t now,
                                                    const Eigen::VectorXd& q) const {
  const Trajectory& traj = plan.trajectory;
  try {
    traj.validate(fmt::format("plan {}", plan.plan_id));
  } catch (const InputError& e) {
    return std::string(e.what());
  }
  if (traj.dof() != model_.dof()) return fmt::format("plan {}: {} joints, the arm has {}", plan.plan_id, traj.dof(), model_.dof());
  if (!traj.joint_names.empty() && traj.joint_names != model_.movableJointNames()) {
    return fmt::format("plan {}: joint names do not match the arm's", plan.plan_id);
  }
  for (int j = 0; j < model_.dof(); ++j) {
    const JointLimits& limits = model_.movableJoint(j).limits;
    for (int w = 0; w < traj.numWaypoints(); ++w) {
      const double v = traj.waypoints(w, j);
      if (limits.has_position_limits && (v < limits.lower + config_.limit_margin || v > limits.upper - config_.limit_margin)) {
        return fmt::format("plan {}: waypoint {} joint {} at {:.4f} rad is outside [{:.4f}, {:.4f}]", plan.plan_id, w,
                           j + 1, v, limits.lower + config_.limit_margin, limits.upper - config_.limit_margin);
      }
      if (w > 0 && limits.velocity > 0.0) {
        const double speed = std::abs(v - traj.waypoints(w - 1, j)) / (traj.times[w] - traj.times[w - 1]);
        if (speed > config_.velocity_scale * limits.velocity) {
          return fmt::format("plan {}: joint {} moves at {:.3f} rad/s before waypoint {}, limit {:.3f}", plan.plan_id,
                             j + 1, speed, w, config_.velocity_scale * limits.velocity);
        }
      }
    }
  }
  const double t = plan.timeAt(now);
  if (plan.finishedAt(now)) return fmt::format("plan {}: already over ({:.3f} s after its start)", plan.plan_id, t);
  if (-t > config_.max_start_delay) {
    return fmt::format("plan {}: starts {:.3f} s in the future, more than {:.3f} s", plan.plan_id, -t, config_.max_start_delay);
  }
  const Eigen::VectorXd deviation = (traj.positionAt(t) - q).cwiseAbs();
  Eigen::Index joint = 0;
  if (deviation.maxCoeff(&joint) > config_.max_start_deviation) {
    return fmt::format("plan {}: starts {:.4f} rad from the arm at joint {} (max {:.4f})", plan.plan_id,
                       deviation[joint], joint + 1, config_.max_start_deviation);
  }
  return std::nullopt;
}

std::optional<std::string> ArmController::offerPlan(const TimedPlan& plan, int64_t now, const Eigen::VectorXd& q) {
  if (mode_ == ArmMode::kEstop) return fmt::format("plan {}: refused, emergency stop latched", plan.plan_id);
  if (plan.plan_id < newest_plan_id_) {
    return fmt::format("plan {}: out of order, plan {} is newer", plan.plan_id, newest_plan_id_);
  }
  if (plan.plan_id == newest_plan_id_) {
    // A republished plan only proves the commander is alive; the first copy anchored the motion.
    if (newest_refused_) return fmt::format("plan {}: already refused", plan.plan_id);
    if (mode_ == ArmMode::kTracking) last_alive_ = now;
    return std::nullopt;
  }
  newest_plan_id_ = plan.plan_id;
  newest_refused_ = false;
  if (auto reason = checkPlan(plan, now, q)) {
    newest_refused_ = true;
    hold(ArmMode::kHolding, q, *reason);
    return reason;
  }
  plan_ = plan;
  mode_ = ArmMode::kTracking;
  last_alive_ = now;
  log(fmt::format("tracking plan {} ({} waypoints, {:.2f} s)", plan.plan_id, plan.trajectory.numWaypoints(),
                  plan.trajectory.duration()));
  return std::nullopt;
}

void ArmController::refuse(const std::string& reason, const Eigen::VectorXd& q) {
  if (mode_ != ArmMode::kEstop) hold(ArmMode::kHolding, q, reason);
}

void ArmController::commandAlive(int64_t now) { last_alive_ = std::max(last_alive_, now); }

void ArmController::setEstop(bool engage, int64_t now, const Eigen::VectorXd& q, const std::string& why) {
  if (engage) {
    if (mode_ != ArmMode::kEstop) hold(ArmMode::kEstop, q, "emergency stop: " + why);
  } else if (mode_ == ArmMode::kEstop) {
    hold(ArmMode::kHolding, q, "emergency stop released: " + why);
  }
  last_alive_ = now;
}

void ArmController::hold(ArmMode mode, const Eigen::VectorXd& q, const std::string& why) {
  mode_ = mode;
  q_hold_ = q;
  log(fmt::format("{}; {} at the current position", why, toString(mode)));
}

Eigen::VectorXd ArmController::update(int64_t now, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                                      const Eigen::VectorXd& external) {
  const int n = model_.dof();
  if (mode_ == ArmMode::kTracking) {
    if (config_.watchdog_timeout > 0.0 && 1e-6 * static_cast<double>(now - last_alive_) > config_.watchdog_timeout) {
      hold(ArmMode::kHolding, q, fmt::format("watchdog: no plan or commander heartbeat for {:.3f} s", config_.watchdog_timeout));
    } else if (plan_.finishedAt(now)) {
      mode_ = ArmMode::kIdle;
      q_hold_ = plan_.trajectory.waypoints.row(plan_.trajectory.numWaypoints() - 1).transpose();
      log(fmt::format("plan {} done; idle", plan_.plan_id));
    }
  }
  Eigen::VectorXd dq_desired = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd ddq_desired = Eigen::VectorXd::Zero(n);
  if (mode_ == ArmMode::kTracking) {
    const double t = plan_.timeAt(now);
    q_desired_ = plan_.trajectory.positionAt(t);
    dq_desired = plan_.trajectory.velocityAt(t);
    const double w = config_.acceleration_feedforward_window;
    if (w > 0.0) {
      ddq_desired = (plan_.trajectory.velocityAt(t + 0.5 * w) - plan_.trajectory.velocityAt(t - 0.5 * w)) / w;
    }
  } else {
    q_desired_ = q_hold_;
  }
  // Spring-damper p plus the brake on speed above the limit (extra damping on the excess).
  const double dt = config_.control_period;
  Eigen::VectorXd damping = config_.damping;
  Eigen::VectorXd p = config_.stiffness.cwiseProduct(q_desired_ - q - dt * dq) + config_.damping.cwiseProduct(dq_desired - dq);
  for (int j = 0; j < n; ++j) {
    const double vmax = model_.movableJoint(j).limits.velocity;
    if (vmax <= 0.0) continue;
    const double excess = dq[j] - std::clamp(dq[j], -vmax, vmax);
    if (excess != 0.0) {
      const double brake = config_.velocity_brake * config_.damping[j];
      p[j] -= brake * excess;
      damping[j] += brake;
    }
  }
  if (ddq_desired.squaredNorm() > 0.0) p += dynamics_.massMatrix(q) * ddq_desired;
  Eigen::VectorXd tau = p;
  if (dt > 0.0) {
    // Stable PD (Tan et al. 2011): the damper acts on the velocity after the step. With gravity
    // and Coriolis compensated, M q̈ = τ_pd + τ_ext and τ_pd = p − Δt D q̈ give
    // (M + Δt D) q̈ = p + τ_ext. At rest under a steady push q̈ = 0, so the static stiffness
    // stays K.
    Eigen::MatrixXd implicit = dynamics_.massMatrix(q);
    implicit.diagonal() += dt * damping;
    const Eigen::VectorXd ddq = implicit.ldlt().solve(p + (external.size() ? external : Eigen::VectorXd::Zero(n)));
    tau = p - dt * damping.cwiseProduct(ddq);
  }
  if (config_.gravity_compensation) tau += dynamics_.compute(q, dq, Eigen::VectorXd::Zero(n));
  for (int j = 0; j < n; ++j) {
    const Joint& joint = model_.movableJoint(j);
    if (config_.damping_feedforward) tau[j] += joint.damping * dq_desired[j];
    const double effort = joint.limits.effort;
    if (effort > 0.0) tau[j] = std::clamp(tau[j], -effort, effort);
  }
  return tau;
}

}  // namespace phri
