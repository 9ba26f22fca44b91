#pragma once
/// @file
/// The simulated arm: Bullet physics, the driver's controller and a joint torque sensor model,
/// advanced one fixed physics step at a time on a simulated clock.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include <phri/driver/arm_controller.hpp>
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

/// Runs the arm in simulated time: step() advances 1/physics_rate s; status() is the sample a
/// hardware driver would publish. Its external torque is what a gravity-free joint torque
/// sensor would report: Jᵀ of the wrench applied this step (world point Jacobian of the push
/// point, linear and angular rows), plus configured bias and seeded Gaussian noise.
/// The model must outlive the object.
class SimulatedArm {
 public:
  SimulatedArm(const RobotModel& model, const SimulatedArmConfig& config, int64_t start_utime,
               ArmController::EventLog log = {});

  /// Advances one physics step: control law at the measured state, wrench, Bullet.
  void step();
  /// True when the current step is one on which the status is to be published.
  bool statusDue() const { return step_count_ % status_divider_ == 0; }
  /// The sample at the current time (draws fresh sensor noise: call once per publication).
  ArmStatus status();

  int64_t utime() const { return utime_; }
  int64_t stepPeriodUs() const { return step_us_; }
  const RobotModel& model() const { return model_; }
  ArmController& controller() { return controller_; }
  BulletArm& physics() { return arm_; }

  /// Offers a plan to the controller at the current time; the refusal reason, if any.
  std::optional<std::string> offerPlan(const TimedPlan& plan) { return controller_.offerPlan(plan, utime_, arm_.q()); }
  void refusePlan(const std::string& reason) { controller_.refuse(reason, arm_.q()); }
  void setEstop(bool engage, const std::string& why) { controller_.setEstop(engage, utime_, arm_.q(), why); }
  void commandAlive() { controller_.commandAlive(utime_); }
  /// Applies `wrench` from now for its duration, replacing the previous one. Returns the reason
  /// when refused (unknown link, non-finite, negative duration, older than the current one).
  std::optional<std::string> applyWrench(const TimedWrench& wrench);
  /// Joint torque Jᵀw of the wrench acting now (zero when none).
  Eigen::VectorXd externalTorque();

 private:
  const RobotModel& model_;
  SimulatedArmConfig config_;
  BulletArm arm_;
  ArmController controller_;
  ForwardKinematics fk_;
  int64_t utime_;
  int64_t step_us_;
  int64_t step_count_ = 0;
  int64_t status_divider_;
  int64_t seq_ = 0;
  std::mt19937_64 rng_;
  Eigen::VectorXd last_tau_;
  struct ActiveWrench {
    TimedWrench wrench;
    int link = -1;
    int64_t until = 0;
  };
  std::optional<ActiveWrench> wrench_;
  Jacobian jacobian_;
};

}  // namespace phri
