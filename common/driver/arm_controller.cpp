#include <phri/driver/arm_controller.hpp>

#include <Eigen/Cholesky>
#include <fmt/format.h>

#include <cmath>
#include <vector>

#include <phri/util/error.hpp>

namespace phri {
namespace {

/// One step of the stable PD (Tan et al. 2011) inside the velocity governor and the effort
/// limits, solved together. Each joint is free (its torque the spring-damper's, p − Δt d q̈),
/// held (its acceleration fixed so that it ends the step at its governed speed; its torque what
/// that takes) or saturated (its torque at the effort limit; its acceleration what that gives).
/// With gravity and Coriolis compensated, M q̈ = τ_pd + e, so the free rows read
/// (M + Δt D) q̈ = p + e and the saturated ones M q̈ = s + e; the held accelerations are given.
/// Clamping the torques afterwards instead would leave the others' accelerations, which were
/// solved for the unclamped torques, to the coupling through M: a 0.09 rad set-point step while
/// the arm ran at its velocity limits sent the wrist to 2.9 × its limit that way.
/// A joint is held at most once and stays saturated once holding it took more than its effort:
/// at most three changes per joint, so the passes end.
struct LimitedStep {
  Eigen::VectorXd tau;  ///< τ_pd
  bool limited_velocity = false, limited_effort = false;
};

LimitedStep limitedStep(const Eigen::MatrixXd& mass, const Eigen::VectorXd& dt_damping, const Eigen::VectorXd& p,
                        const Eigen::VectorXd& e, const Eigen::VectorXd& bias, const Eigen::VectorXd& dq,
                        const Eigen::VectorXd& governed_speed, const Eigen::VectorXd& effort, double dt) {
  enum class Mode { kFree, kHeld, kSaturated };
  const auto n = p.size();
  std::vector<Mode> mode(static_cast<size_t>(n), Mode::kFree);
  std::vector<bool> hold_failed(static_cast<size_t>(n), false);
  Eigen::VectorXd value = Eigen::VectorXd::Zero(n);  // a held acceleration or a saturated τ_pd
  LimitedStep step;
  for (Eigen::Index pass = 0; pass <= 3 * n; ++pass) {
    std::vector<Eigen::Index> unknown;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (mode[j] != Mode::kHeld) unknown.push_back(j);
    }
    Eigen::VectorXd ddq = value;
    if (!unknown.empty()) {
      const auto m = static_cast<Eigen::Index>(unknown.size());
      Eigen::MatrixXd a(m, m);
      Eigen::VectorXd b(m);
      for (Eigen::Index r = 0; r < m; ++r) {
        const Eigen::Index j = unknown[r];
        b[r] = (mode[j] == Mode::kFree ? p[j] : value[j]) + e[j];
        for (Eigen::Index k = 0; k < n; ++k) {
          if (mode[k] == Mode::kHeld) b[r] -= mass(j, k) * value[k];
        }
        for (Eigen::Index c = 0; c < m; ++c) a(r, c) = mass(j, unknown[c]);
        if (mode[j] == Mode::kFree) a(r, r) += dt_damping[j];
      }
      const Eigen::VectorXd solved = a.ldlt().solve(b);
      for (Eigen::Index r = 0; r < m; ++r) ddq[unknown[r]] = solved[r];
    }
    step.tau = p - dt_damping.cwiseProduct(ddq);
    const Eigen::VectorXd inertial = mass * ddq - e;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (mode[j] == Mode::kHeld) step.tau[j] = inertial[j];
      if (mode[j] == Mode::kSaturated) step.tau[j] = value[j];
    }
    // Speeds first: a joint that would pass its governed speed is held, saturated or not,
    // unless holding it has already taken more than its effort.
    bool changed = false;
    for (Eigen::Index j = 0; j < n; ++j) {
      const double vmax = governed_speed[j];
      const double next = dq[j] + dt * ddq[j];
      if (mode[j] == Mode::kHeld || hold_failed[j] || vmax <= 0.0 || std::abs(next) <= vmax) continue;
      mode[j] = Mode::kHeld;
      value[j] = (std::copysign(vmax, next) - dq[j]) / dt;
      step.limited_velocity = changed = true;
    }
    if (changed) continue;  // solve again before judging torques
    for (Eigen::Index j = 0; j < n; ++j) {
      const double total = step.tau[j] + bias[j];
      if (mode[j] == Mode::kSaturated || effort[j] <= 0.0 || std::abs(total) <= effort[j]) continue;
      if (mode[j] == Mode::kHeld) hold_failed[j] = true;
      mode[j] = Mode::kSaturated;
      value[j] = std::copysign(effort[j], total) - bias[j];
      step.limited_effort = changed = true;
    }
    if (!changed) break;
  }
  return step;
}

}  // namespace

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
  if (!(config_.velocity_scale > 0.0 && config_.velocity_scale <= 1.0)) {
    throw InputError("arm controller", fmt::format("velocity_scale {} is not in (0, 1]", config_.velocity_scale));
  }
  if (!(config_.velocity_governor >= 0.0 && config_.velocity_governor <= 1.0)) {
    throw InputError("arm controller", fmt::format("velocity_governor {} is not in [0, 1]", config_.velocity_governor));
  }
  if (!(config_.overspeed_time >= 0.0)) {
    throw InputError("arm controller", fmt::format("overspeed_time {} is negative", config_.overspeed_time));
  }
  if (!(config_.overspeed_stop == 0.0 || config_.overspeed_stop > 1.0)) {
    throw InputError("arm controller", fmt::format("overspeed_stop {} is neither 0 (off) nor above 1: it would stop "
                                                   "an arm moving within its velocity limits", config_.overspeed_stop));
  }
  reset(0, Eigen::VectorXd::Zero(n));
}

void ArmController::reset(int64_t utime, const Eigen::VectorXd& q) {
  mode_ = ArmMode::kIdle;
  plan_ = TimedPlan{};
  last_alive_ = utime;
  started_ = utime;
  overspeed_since_ = -1;
  reason_.clear();
  q_hold_ = q;
  q_desired_ = q;
  dq_desired_ = Eigen::VectorXd::Zero(q.size());
  ddq_desired_ = Eigen::VectorXd::Zero(q.size());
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
  for (int j = 0; j < model_.dof() && !config_.test_faults.ignore_plan_limits; ++j) {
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
  if (config_.max_plan_age > 0.0 && t > config_.max_plan_age) {
    return fmt::format("plan {}: stale, started {:.3f} s before it arrived (max {:.3f} s)", plan.plan_id, t,
                       config_.max_plan_age);
  }
  if (plan.finishedAt(now)) return fmt::format("plan {}: already over ({:.3f} s after its start)", plan.plan_id, t);
  if (-t > config_.max_start_delay) {
    return fmt::format("plan {}: starts {:.3f} s in the future, more than {:.3f} s", plan.plan_id, -t, config_.max_start_delay);
  }
  const Eigen::VectorXd start = traj.positionAt(t);
  const Eigen::VectorXd deviation = (start - q).cwiseAbs();
  Eigen::Index joint = 0;
  if (deviation.maxCoeff(&joint) <= config_.max_start_deviation) return std::nullopt;
  if (mode_ == ArmMode::kTracking && !plan_.finishedAt(now)) {
    // A person pushing the compliant arm holds it off its set point, by more than the allowance
    // at times; a plan that goes on from the tracked plan's set point changes the command by no
    // more than one from the arm would.
    const Eigen::VectorXd setpoint = model_.clampToPositionLimits(plan_.trajectory.positionAt(plan_.timeAt(now)));
    Eigen::Index setpoint_joint = 0;
    const double from_setpoint = (start - setpoint).cwiseAbs().maxCoeff(&setpoint_joint);
    if (from_setpoint <= config_.max_start_deviation) return std::nullopt;
    return fmt::format("plan {}: starts {:.4f} rad from the arm at joint {} and {:.4f} rad from the tracked plan at joint {} (max {:.4f})",
                       plan.plan_id, deviation[joint], joint + 1, from_setpoint, setpoint_joint + 1, config_.max_start_deviation);
  }
  return fmt::format("plan {}: starts {:.4f} rad from the arm at joint {} (max {:.4f})", plan.plan_id,
                     deviation[joint], joint + 1, config_.max_start_deviation);
}

std::optional<std::string> ArmController::offerPlan(const TimedPlan& plan, int64_t now, const Eigen::VectorXd& q) {
  if (mode_ == ArmMode::kEstop) {
    if (plan.plan_id > newest_plan_id_) refused_plan_id_ = plan.plan_id;
    return fmt::format("plan {}: refused, emergency stop latched", plan.plan_id);
  }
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
  std::optional<std::string> reason;
  const double since_start = 1e-6 * static_cast<double>(now - started_);
  if (config_.start_guard > 0.0 && since_start < config_.start_guard) {
    reason = fmt::format("plan {}: start guard, arrived {:.3f} s after the driver started (guard {:.3f} s)",
                         plan.plan_id, since_start, config_.start_guard);
  } else {
    reason = checkPlan(plan, now, q);
  }
  if (reason) {
    newest_refused_ = true;
    refused_plan_id_ = plan.plan_id;
    hold(ArmMode::kHolding, q, *reason);
    return reason;
  }
  plan_ = plan;
  mode_ = ArmMode::kTracking;
  reason_.clear();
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
  reason_ = why;
  log(fmt::format("{}; {} at the current position", why, toString(mode)));
}

void ArmController::checkOverspeed(int64_t now, const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  if (config_.overspeed_stop <= 0.0 || dq.size() != model_.dof()) return;
  for (int j = 0; j < model_.dof(); ++j) {
    const double vmax = model_.movableJoint(j).limits.velocity;
    if (vmax <= 0.0 || !(std::abs(dq[j]) > config_.overspeed_stop * vmax)) continue;
    if (overspeed_since_ < 0) overspeed_since_ = now;
    if (1e-6 * static_cast<double>(now - overspeed_since_) < config_.overspeed_time - 1e-9) return;
    if (mode_ == ArmMode::kEstop) {
      q_hold_ = q;  // stop where it can, not pulled back at full effort to where it was
    } else {
      hold(ArmMode::kEstop, q,
           fmt::format("emergency stop: overspeed, joint {} at {:.2f} rad/s (limit {:.2f}, stop above {:g} × for {:g} s)",
                       model_.movableJoint(j).name, dq[j], vmax, config_.overspeed_stop, config_.overspeed_time));
    }
    return;
  }
  overspeed_since_ = -1;
}

void ArmController::advance(int64_t now, const Eigen::VectorXd& q) {
  const int n = model_.dof();
  if (mode_ == ArmMode::kTracking) {
    if (config_.watchdog_timeout > 0.0 && 1e-6 * static_cast<double>(now - last_alive_) > config_.watchdog_timeout) {
      hold(ArmMode::kHolding, q, fmt::format("watchdog: no plan or commander heartbeat for {:.3f} s", config_.watchdog_timeout));
    } else if (plan_.finishedAt(now)) {
      mode_ = ArmMode::kIdle;
      q_hold_ = plan_.trajectory.waypoints.row(plan_.trajectory.numWaypoints() - 1).transpose();
      reason_ = fmt::format("plan {} done", plan_.plan_id);
      log(fmt::format("plan {} done; idle", plan_.plan_id));
    }
  }
  dq_desired_.setZero(n);
  ddq_desired_.setZero(n);
  if (mode_ == ArmMode::kTracking) {
    const double t = plan_.timeAt(now);
    q_desired_ = plan_.trajectory.positionAt(t);
    dq_desired_ = plan_.trajectory.velocityAt(t);
    const double w = config_.acceleration_feedforward_window;
    if (w > 0.0) {
      ddq_desired_ = (plan_.trajectory.velocityAt(t + 0.5 * w) - plan_.trajectory.velocityAt(t - 0.5 * w)) / w;
    }
  } else {
    q_desired_ = q_hold_;
  }
  // A set point never lies beyond a position limit (a hold where the arm was pushed past one).
  for (int j = 0; j < n; ++j) {
    const double clamped = model_.movableJoint(j).limits.clamp(q_desired_[j]);
    if (clamped != q_desired_[j]) {
      q_desired_[j] = clamped;
      limited_ |= kLimitedPosition;
    }
  }
}

Eigen::VectorXd ArmController::velocityCommand(int64_t now, const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  checkOverspeed(now, q, dq);
  advance(now, q);
  const int n = model_.dof();
  Eigen::VectorXd command = dq_desired_ + config_.velocity_gain * (q_desired_ - q);
  for (int j = 0; j < n; ++j) {
    const JointLimits& limits = model_.movableJoint(j).limits;
    const double fraction = config_.velocity_governor > 0.0 ? config_.velocity_governor : 1.0;
    if (limits.velocity > 0.0) {
      const double vmax = fraction * limits.velocity;
      const double clamped = std::clamp(command[j], -vmax, vmax);
      if (clamped != command[j]) limited_ |= kLimitedVelocity;
      command[j] = clamped;
    }
    if (limits.has_position_limits &&
        ((q[j] >= limits.upper && command[j] > 0.0) || (q[j] <= limits.lower && command[j] < 0.0))) {
      command[j] = 0.0;
      limited_ |= kLimitedPosition;
    }
  }
  return command;
}

Eigen::VectorXd ArmController::update(int64_t now, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                                      const Eigen::VectorXd& external) {
  const int n = model_.dof();
  checkOverspeed(now, q, dq);
  advance(now, q);
  const Eigen::VectorXd& dq_desired = dq_desired_;
  const Eigen::VectorXd& ddq_desired = ddq_desired_;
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
  // Gravity and Coriolis compensation and the damping feed-forward: added to every command.
  Eigen::VectorXd bias = Eigen::VectorXd::Zero(n);
  if (config_.gravity_compensation) bias = dynamics_.compute(q, dq, Eigen::VectorXd::Zero(n));
  for (int j = 0; j < n && config_.damping_feedforward; ++j) bias[j] += model_.movableJoint(j).damping * dq_desired[j];
  Eigen::VectorXd tau = p;
  if (dt > 0.0) {
    // Stable PD (Tan et al. 2011): the damper acts on the velocity after the step. With gravity
    // and Coriolis compensated, M q̈ = τ_pd + τ_ext and τ_pd = p − Δt D q̈ give
    // (M + Δt D) q̈ = p + τ_ext. At rest under a steady push q̈ = 0, so the static stiffness
    // stays K.
    const Eigen::MatrixXd mass = dynamics_.massMatrix(q);
    const Eigen::VectorXd ext = external.size() ? external : Eigen::VectorXd::Zero(n);
    Eigen::MatrixXd implicit = mass;
    implicit.diagonal() += dt * damping;
    const Eigen::VectorXd ddq = Eigen::LDLT<Eigen::MatrixXd>(implicit).solve(p + ext);
    tau = p - dt * damping.cwiseProduct(ddq);
    // The velocity governor and the effort limits (limitedStep), only when a joint's next speed
    // comes within 5 % of its governed speed or a torque passes its effort: most steps are far
    // from every limit.
    Eigen::VectorXd governed_speed = Eigen::VectorXd::Zero(n), effort(n);
    bool near = false;
    for (int j = 0; j < n; ++j) {
      const JointLimits& limits = model_.movableJoint(j).limits;
      if (config_.velocity_governor > 0.0 && limits.velocity > 0.0) governed_speed[j] = config_.velocity_governor * limits.velocity;
      effort[j] = limits.effort;
      near = near || (governed_speed[j] > 0.0 && std::abs(dq[j] + dt * ddq[j]) > 0.95 * governed_speed[j]) ||
             (effort[j] > 0.0 && std::abs(tau[j] + bias[j]) > effort[j]);
    }
    if (near) {
      // The prediction includes the URDF joint damping the feed-forward leaves (d (q̇_d − q̇)).
      Eigen::VectorXd e = ext;
      for (int j = 0; j < n && config_.damping_feedforward; ++j) e[j] += model_.movableJoint(j).damping * (dq_desired[j] - dq[j]);
      const LimitedStep step = limitedStep(mass, dt * damping, p, e, bias, dq, governed_speed, effort, dt);
      if (step.limited_velocity || step.limited_effort) tau = step.tau;
      if (step.limited_velocity) limited_ |= kLimitedVelocity;
      if (step.limited_effort) limited_ |= kLimitedEffort;
    }
  }
  tau += bias;
  for (int j = 0; j < n; ++j) {
    const double effort = model_.movableJoint(j).limits.effort;
    if (effort > 0.0 && std::abs(tau[j]) > effort) {  // the plain PD; with a control period, rounding
      tau[j] = std::clamp(tau[j], -effort, effort);
      limited_ |= kLimitedEffort;
    }
  }
  return tau;
}

}  // namespace phri
