#pragma once
/// @file
/// The arm driver's contract over any hardware backend: plan acceptance and refusal, tracking,
/// joint limits, the velocity governor, command expiry (watchdog), start guard, e-stop latch,
/// and the ARM_STATUS sample at its rate (docs/driver-contract.md). No LCM, no clock: every
/// call takes the driver time it happens at.

#include <optional>
#include <string>

#include <phri/driver/arm_controller.hpp>
#include <phri/driver/arm_hardware.hpp>

namespace phri {

struct DriverCoreConfig {
  ArmControllerConfig control;
  double status_rate = 100.0;  ///< Hz of ARM_STATUS; the control rate must be a multiple
  /// Torque backends: run the impedance as a stable PD over the backend's control period
  /// (sets control.control_period).
  bool stable_pd = true;
};

/// Owns an ArmController and drives `hardware` with it:
///
///   start(t)            holds where the arm is; t is the driver's first status (start guard)
///   tick(t)             one control period: readState, control law, write
///   statusDue()         true on every (control rate / status rate)-th period, and at start
///   status(t)           the ARM_STATUS sample (reads the torques, takes the limited bits)
///
/// offerPlan / refusePlan / setEstop / commandAlive forward the bus's messages at driver time.
/// The model and hardware must outlive the object.
class DriverCore {
 public:
  /// Throws InputError when the rates do not divide or the gains do not fit the model.
  DriverCore(const RobotModel& model, ArmHardware& hardware, DriverCoreConfig config,
             ArmController::EventLog log = {});

  void start(int64_t utime);
  void tick(int64_t now);
  bool statusDue() const { return ticks_ % status_divider_ == 0; }
  ArmStatus status(int64_t now);

  std::optional<std::string> offerPlan(const TimedPlan& plan, int64_t now);
  void refusePlan(const std::string& reason);
  void setEstop(bool engage, int64_t now, const std::string& why);
  void commandAlive(int64_t now) { controller_.commandAlive(now); }

  ArmController& controller() { return controller_; }
  const ArmController& controller() const { return controller_; }
  ArmHardware& hardware() { return hardware_; }
  const RobotModel& model() const { return model_; }
  /// µs between two ticks (the backend's control period, rounded).
  int64_t periodUs() const { return period_us_; }

 private:
  const RobotModel& model_;
  ArmHardware& hardware_;
  DriverCoreConfig config_;
  ArmController controller_;
  int64_t period_us_;
  int64_t status_divider_;
  int64_t ticks_ = 0;
  int64_t seq_ = 0;
  int32_t limited_ = 0;
};

}  // namespace phri
