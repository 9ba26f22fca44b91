#pragma once
/// @file
/// The simulated arm: the Bullet backend of the driver core (BulletBackend: physics and a
/// joint torque sensor model) and the core itself, advanced one fixed physics step at a time
/// on a simulated clock.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include <phri/driver/driver_core.hpp>
#include <phri/robot/forward_kinematics.hpp>
#include <phri/sim/bullet_arm.hpp>

namespace phri {

struct SimulatedArmConfig {
  double physics_rate = 1000.0;  ///< Hz, fixed step
  double status_rate = 100.0;    ///< Hz, ARM_STATUS (a divisor of physics_rate)
  Eigen::VectorXd initial_q;     ///< rad; empty: all zero
  BulletArmOptions physics;
  ArmControllerConfig control;
  /// Run the impedance as a stable PD over the physics step (sets control.control_period).
  bool stable_pd = true;
  /// Torque sensor model of tau_external: Jᵀw + bias + N(0, σ²), per joint, N·m; empty = 0.
  Eigen::VectorXd sensor_noise, sensor_bias;
  /// Noise on tau_measured, N·m per joint; empty = 0.
  Eigen::VectorXd measured_noise;
  uint64_t seed = 1;             ///< of all sensor noise
};

/// Bullet as a torque-mode ArmHardware: readState() is Bullet's q, q̇ (and the exact Jᵀw of the
/// wrench for the stable PD's prediction); readTorques() what a gravity-free joint torque sensor
/// would report: Jᵀ of the wrench applied this step (world point Jacobian of the push point,
/// linear and angular rows), plus configured bias and seeded Gaussian noise; tau_measured is the
/// last written torque plus its noise. advance() steps the physics with the written torque.
/// Nothing of the driver contract is here.
class BulletBackend : public ArmHardware {
 public:
  BulletBackend(const RobotModel& model, const SimulatedArmConfig& config);

  CommandMode commandMode() const override { return CommandMode::kTorque; }
  double controlPeriod() const override { return 1e-6 * static_cast<double>(step_us_); }
  JointState readState() override;
  /// Draws fresh sensor noise: called once per status.
  JointTorques readTorques() override;
  void write(const Eigen::VectorXd& torque) override { tau_ = torque; }

  /// One physics step with the last written torque and the wrench acting at `utime`.
  void advance(int64_t utime);
  int64_t stepUs() const { return step_us_; }
  /// Sets the time of the state Bullet holds (the start), without stepping.
  void setTime(int64_t utime) { now_ = utime; }

  /// Applies `wrench` from `now` for its duration, replacing the previous one. Returns the
  /// reason when refused (unknown link, non-finite, negative duration, older than the current one).
  std::optional<std::string> applyWrench(const TimedWrench& wrench, int64_t now);
  /// Joint torque Jᵀw of the wrench acting at `now` (zero when none).
  Eigen::VectorXd externalTorque(int64_t now);
  BulletArm& physics() { return arm_; }

 private:
  const RobotModel& model_;
  SimulatedArmConfig config_;
  BulletArm arm_;
  ForwardKinematics fk_;
  int64_t step_us_;
  int64_t now_ = 0;  ///< the time of the state Bullet holds (advance()'s end)
  std::mt19937_64 rng_;
  Eigen::VectorXd tau_;
  struct ActiveWrench {
    TimedWrench wrench;
    int link = -1;
    int64_t until = 0;
  };
  std::optional<ActiveWrench> wrench_;
  Jacobian jacobian_;
};

/// Runs the arm in simulated time: step() is one driver-core tick plus one physics step of
/// 1/physics_rate s; status() is the sample the driver publishes. The model must outlive the
/// object.
class SimulatedArm {
 public:
  SimulatedArm(const RobotModel& model, const SimulatedArmConfig& config, int64_t start_utime,
               ArmController::EventLog log = {});

  /// Advances one physics step: control law at the measured state, wrench, Bullet.
  void step();
  /// True when the current step is one on which the status is to be published.
  bool statusDue() const { return core_.statusDue(); }
  /// The sample at the current time (draws fresh sensor noise: call once per publication).
  ArmStatus status() { return core_.status(utime_); }

  int64_t utime() const { return utime_; }
  int64_t stepPeriodUs() const { return backend_.stepUs(); }
  const RobotModel& model() const { return model_; }
  ArmController& controller() { return core_.controller(); }
  DriverCore& core() { return core_; }
  BulletArm& physics() { return backend_.physics(); }

  /// Offers a plan to the controller at the current time; the refusal reason, if any.
  std::optional<std::string> offerPlan(const TimedPlan& plan) { return core_.offerPlan(plan, utime_); }
  void refusePlan(const std::string& reason) { core_.refusePlan(reason); }
  void setEstop(bool engage, const std::string& why) { core_.setEstop(engage, utime_, why); }
  void commandAlive() { core_.commandAlive(utime_); }
  /// Applies `wrench` from now for its duration (BulletBackend::applyWrench).
  std::optional<std::string> applyWrench(const TimedWrench& wrench) { return backend_.applyWrench(wrench, utime_); }
  /// Joint torque Jᵀw of the wrench acting now (zero when none).
  Eigen::VectorXd externalTorque() { return backend_.externalTorque(utime_); }

 private:
  static DriverCoreConfig coreConfig(const SimulatedArmConfig& config);
  const RobotModel& model_;
  BulletBackend backend_;
  DriverCore core_;
  int64_t utime_;
};

}  // namespace phri
