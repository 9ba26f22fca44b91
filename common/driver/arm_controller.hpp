#pragma once
/// @file
/// The arm driver's logic, independent of the clock, of LCM and of Bullet: joint impedance
/// control with gravity compensation, plan acceptance, limits, watchdog and emergency stop.

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>

#include <phri/dynamics/rnea.hpp>
#include <phri/messages/arm.hpp>
#include <phri/robot/robot_model.hpp>

namespace phri {

/// Contract breaches on purpose, for testing a conformance check against a broken driver
/// (`phri driver-check`, tests/integration/driver_check.sh). Never set on a real arm: the
/// services log a warning at start when one is.
struct DriverTestFaults {
  bool ignore_plan_limits = false;  ///< accept plans outside the position and velocity limits
  bool flip_torque_sign = false;    ///< report tau_external with the wrong sign
  bool any() const { return ignore_plan_limits || flip_torque_sign; }
};

struct ArmControllerConfig {
  /// Joint impedance τ = g(q) + C(q,q̇)q̇ + K(q_d − q) + D(q̇_d − q̇): N·m/rad and N·m·s/rad per
  /// joint. Empty: defaults_for() of the model.
  Eigen::VectorXd stiffness, damping;
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);  ///< m/s², for compensation
  bool gravity_compensation = true;
  /// Feed forward the URDF's joint damping at the planned velocity (the arm's own loss).
  bool damping_feedforward = true;
  /// Feed forward M(q)·q̈_d, with q̈_d the plan's velocity change over this window centred on
  /// now, s (0: off). A piecewise-linear plan steps its velocity at every waypoint; without it
  /// the compliant impedance law lags each step by about Δv/ω (0.04 rad on a planned plan).
  double acceleration_feedforward_window = 0.05;
  double max_start_deviation = 0.1;  ///< rad: plan position at "now" vs measured, per joint
  double max_start_delay = 5.0;      ///< s a plan may start in the future
  double limit_margin = 0.0;         ///< rad a plan must stay inside the position limits
  /// Plan joint speed ≤ scale · URDF velocity limit (≤ 1): a faster plan is refused, never
  /// tracked or slowed, so what the arm does is what the planner planned.
  double velocity_scale = 1.0;
  /// Velocity governor: with a control period (stable PD), a joint whose predicted next-step
  /// speed exceeds this fraction of the URDF limit is held to end the step at that speed, the
  /// other joints and the effort limits solved with it, so the arm never passes the limit even
  /// when catching up on a plan that runs at the limit (the impedance overshoots 1–2 % there).
  /// Only a joint at its effort limit cannot be held. 0: off.
  double velocity_governor = 0.999;
  /// s after reset() (the driver's first status) during which every plan is refused: a
  /// commander left running from an earlier run must not move a freshly started arm. 0: off.
  double start_guard = 0.0;
  /// s: a plan whose start_utime lies more than this before its arrival is refused as stale
  /// (a delayed or replayed message). 0: off.
  double max_plan_age = 0.0;
  /// Velocity-command backends: q̇_cmd = q̇_d + velocity_gain · (q_d − q), 1/s.
  double velocity_gain = 5.0;
  /// s without a new plan, a refresh of the current plan or a commander heartbeat before a
  /// tracking arm stops and holds; 0 disables the watchdog.
  double watchdog_timeout = 3.0;
  /// Extra damping, as a multiple of `damping`, on speed above the URDF velocity limit.
  double velocity_brake = 2.0;
  /// Overspeed stop: a joint measured above this multiple of its URDF velocity limit for
  /// `overspeed_time` latches the emergency stop, holding wherever the arm is while it is still
  /// that fast. Past the governor and the brake, only an external torque beyond the motors'
  /// effort (a push the arm cannot resist) or a fault keeps a joint so fast; pulling it back to
  /// a set point far away at full effort makes the effort-clamped impedance chatter. 0: off.
  double overspeed_stop = 1.5;
  /// s a joint must stay above `overspeed_stop` × its limit: an arm let go far from its set
  /// point passes it for a few ms while every joint pulls at its effort limit (light simulated
  /// wrist links).
  double overspeed_time = 0.01;
  /// s > 0: compute the impedance as a stable PD for this control period (Tan, Liu & Turk,
  /// "Stable Proportional-Derivative Controllers", IEEE CG&A 2011), i.e. as if the spring and
  /// damper acted on the state at the end of the step. Needed in simulation: near the JACO's
  /// aligned-axis poses (joint 2, 4 or 6 near π) two joints drive one light link, whose tiny
  /// inertia makes explicit damping of 8 N·m·s/rad diverge at 1 kHz. 0: the plain PD law.
  double control_period = 0.0;
  DriverTestFaults test_faults;
};

/// Default impedance gains: stiff enough to track a planned motion within 0.02 rad, soft enough
/// that a person moves the end effector by centimetres with tens of newtons, as the paper's
/// impedance-controlled JACO felt; wrist damping stays below what a 1 kHz explicit step of its
/// small inertia tolerates.
void defaultGains(const RobotModel& model, Eigen::VectorXd& stiffness, Eigen::VectorXd& damping);

/// The arm driver's state machine and control law (modes as arm_status_t):
///
///   idle ──accepted plan──▶ tracking ──plan over──▶ idle (holding the last waypoint)
///     tracking ──rejected plan | watchdog──▶ holding (where the arm was)
///     any ──ESTOP engage | overspeed──▶ estop (latched; hold) ──release──▶ holding
///
/// With `control_period` > 0 the spring-damper torque p = K(q_d − q − Δt q̇) + D(q̇_d − q̇) is
/// applied as p − Δt D q̈⁺ with q̈⁺ = (M + Δt D)⁻¹(p + τ_ext) (M from RNEA): the damper acts on
/// the next step's velocity, stable whatever the link inertias.
///
/// Safety is here, not in the planner: plans that are malformed, non-finite, out of position
/// or velocity limits, already over, too far in the future or starting away from the measured
/// state are refused with a one-line reason; commanded torques are clamped to the URDF effort
/// limits; speed above the velocity limit is braked. Every decision uses the `utime` passed in,
/// so the same class runs on a simulated or a real clock.
class ArmController {
 public:
  using EventLog = std::function<void(const std::string&)>;
  /// Throws InputError when gain sizes do not match the model.
  ArmController(const RobotModel& model, ArmControllerConfig config, EventLog log = {});

  /// Starts idle, holding `q`, at driver time `utime`.
  void reset(int64_t utime, const Eigen::VectorXd& q);

  /// Offers a plan at driver time `now` with the arm at `q`. Returns the reason when refused.
  /// A plan with the current plan_id refreshes the watchdog; an older plan_id is dropped without
  /// changing mode; any other refusal makes the arm hold.
  std::optional<std::string> offerPlan(const TimedPlan& plan, int64_t now, const Eigen::VectorXd& q);
  /// A plan that could not even be decoded (bad TRAJECTORY message): the arm holds, as for any
  /// refused plan, unless an emergency stop is latched.
  void refuse(const std::string& reason, const Eigen::VectorXd& q);
  /// The commander showed it is alive (e.g. its HEARTBEAT) at driver time `now`.
  void commandAlive(int64_t now);
  /// Engages (latched) or releases the emergency stop.
  void setEstop(bool engage, int64_t now, const Eigen::VectorXd& q, const std::string& why);

  /// Actuator torque for the measured state at driver time `now`; updates the mode (plan end,
  /// watchdog). Clamped to the effort limits. `external` (optional, N·m) is the external joint
  /// torque the stable PD's one-step prediction includes (Tan et al. 2011); a simulator knows
  /// it exactly, without it a steady push meets a slightly different stiffness.
  Eigen::VectorXd update(int64_t now, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                         const Eigen::VectorXd& external = Eigen::VectorXd());
  /// Joint velocity command (rad/s) for a backend that takes velocities (the JACO2 API's
  /// angular velocity mode): q̇_d + velocity_gain (q_d − q), clamped to velocity_governor ×
  /// the URDF velocity limit, and zero on a joint at a position limit moving outward. Updates
  /// the mode as update() does.
  Eigen::VectorXd velocityCommand(int64_t now, const Eigen::VectorXd& q, const Eigen::VectorXd& dq);

  /// kLimited* bits of what the commands limited since the last call; clears them.
  int32_t takeLimited() { const int32_t l = limited_; limited_ = 0; return l; }
  /// Why the controller is in its mode (the last refusal, watchdog, e-stop, …); empty if none.
  const std::string& reason() const { return reason_; }
  /// The newest refused plan_id, -1 when none.
  int64_t refusedPlanId() const { return refused_plan_id_; }

  ArmMode mode() const { return mode_; }
  /// The tracked plan's id, -1 unless tracking.
  int64_t planId() const { return mode_ == ArmMode::kTracking ? plan_.plan_id : -1; }
  /// Trajectory time at `now`, -1 unless tracking.
  double trajectoryTime(int64_t now) const { return mode_ == ArmMode::kTracking ? plan_.timeAt(now) : -1.0; }
  /// The set point of the last update(), rad.
  const Eigen::VectorXd& setpoint() const { return q_desired_; }
  const ArmControllerConfig& config() const { return config_; }

 private:
  std::optional<std::string> checkPlan(const TimedPlan& plan, int64_t now, const Eigen::VectorXd& q) const;
  void hold(ArmMode mode, const Eigen::VectorXd& q, const std::string& why);
  /// The overspeed stop (config_.overspeed_stop) for the state measured at `now`.
  void checkOverspeed(int64_t now, const Eigen::VectorXd& q, const Eigen::VectorXd& dq);
  /// Mode transitions and the set point (q_desired_, dq_desired_, ddq_desired_) at `now`.
  void advance(int64_t now, const Eigen::VectorXd& q);
  void log(const std::string& message) const { if (log_) log_(message); }

  const RobotModel& model_;
  ArmControllerConfig config_;
  EventLog log_;
  InverseDynamics dynamics_;
  ArmMode mode_ = ArmMode::kIdle;
  TimedPlan plan_;
  int64_t newest_plan_id_ = -1;
  bool newest_refused_ = false;
  int64_t last_alive_ = 0;
  int64_t started_ = 0;
  int64_t refused_plan_id_ = -1;
  int32_t limited_ = 0;
  int64_t overspeed_since_ = -1;  ///< utime since when a joint is over the overspeed stop, -1: none
  std::string reason_;
  Eigen::VectorXd q_hold_, q_desired_, dq_desired_, ddq_desired_;
};

}  // namespace phri
