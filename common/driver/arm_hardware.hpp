#pragma once
/// @file
/// What a hardware backend gives the driver core (docs/driver-contract.md, docs/hardware.md):
/// the measured joint state and torques, a command in the backend's own mode, its period.

#include <Eigen/Core>

namespace phri {

/// What the backend's actuators take: joint torques (N·m), or joint velocities (rad/s) as the
/// Kinova JACO2 API's angular velocity mode does.
enum class CommandMode { kTorque, kVelocity };

/// The state the control law reads every period.
struct JointState {
  Eigen::VectorXd q;   ///< rad, URDF convention (continuous joints unwrapped)
  Eigen::VectorXd dq;  ///< rad/s
  /// The external joint torque the stable PD's one-step prediction includes, N·m; empty when
  /// the backend does not know it better than its noisy sensor (hardware).
  Eigen::VectorXd external_prediction;
};

/// The torques reported on ARM_STATUS, read once per status.
struct JointTorques {
  Eigen::VectorXd tau_measured;  ///< actuator torque, N·m
  Eigen::VectorXd tau_external;  ///< gravity free, + means the environment pushes toward +q, N·m
};

/// A hardware backend. The driver core (DriverCore) calls readState() then write() once per
/// control period and readTorques() once per status; everything the contract promises (plan
/// acceptance, limits, watchdog, e-stop, status) is the core's, none of it the backend's.
class ArmHardware {
 public:
  virtual ~ArmHardware() = default;
  virtual CommandMode commandMode() const = 0;
  /// s between two write()s: the backend's control loop (1 ms Bullet step; 10 ms JACO2 base loop).
  virtual double controlPeriod() const = 0;
  virtual JointState readState() = 0;
  virtual JointTorques readTorques() = 0;
  /// One command of commandMode(), one value per joint, already inside the joint's limits.
  virtual void write(const Eigen::VectorXd& command) = 0;
};

}  // namespace phri
