#pragma once
/// @file
/// Plain values the arm driver exchanges with the rest of phri (the LCM contract of
/// docs/driver-contract.md without LCM): status, timed plans, wrenches, modes.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>

#include <phri/trajectory/trajectory.hpp>

namespace phri {

/// What the driver is doing; values are those of arm_status_t::MODE_*.
enum class ArmMode : int8_t { kIdle = 0, kTracking = 1, kHolding = 2, kEstop = 3 };
const char* toString(ArmMode mode);

/// One ARM_STATUS sample.
struct ArmStatus {
  int64_t utime = 0;                ///< µs, the driver's clock (sim time in lockstep)
  int64_t seq = 0;
  Eigen::VectorXd q, dq;            ///< rad, rad/s
  Eigen::VectorXd tau_measured;     ///< actuator torque, N·m
  Eigen::VectorXd tau_external;     ///< external torque, gravity free, + pushes toward +q, N·m
  int64_t plan_id = -1;             ///< tracked plan, -1 when none
  double trajectory_time = -1.0;    ///< s since the plan's start_utime, -1 when none
  ArmMode mode = ArmMode::kIdle;
  /// kLimited* bits: what the driver limited since the previous status (arm_status_t::LIMITED_*).
  int32_t limited = 0;
  int64_t refused_plan_id = -1;     ///< the newest plan the driver refused, -1 when none
  std::string reason;               ///< why the driver is in its mode (a refusal, the watchdog, …), may be empty
};

/// ArmStatus::limited bits (arm_status_t::LIMITED_*).
constexpr int32_t kLimitedVelocity = 1;  ///< a command was reduced so no joint passes its velocity limit
constexpr int32_t kLimitedPosition = 2;  ///< a set point or velocity command was held inside a position limit
constexpr int32_t kLimitedEffort = 4;    ///< a torque command was clamped to the effort limit
constexpr int32_t kLimitedAll = kLimitedVelocity | kLimitedPosition | kLimitedEffort;

/// A TRAJECTORY: a trajectory anchored in the driver's clock.
struct TimedPlan {
  int64_t plan_id = -1;
  int64_t start_utime = 0;  ///< µs at which trajectory.times[0] applies (times are usually from 0)
  Trajectory trajectory;
  /// Trajectory time (s since start_utime) at driver time `utime`; ±infinity when the two are
  /// further apart than int64 µs can say (a start_utime off by centuries, from a bad message).
  double timeAt(int64_t utime) const {
    int64_t elapsed = 0;
    if (__builtin_sub_overflow(utime, start_utime, &elapsed)) {
      return utime > start_utime ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
    }
    return 1e-6 * static_cast<double>(elapsed);
  }
  /// True once the trajectory's last waypoint time has passed.
  bool finishedAt(int64_t utime) const {
    return trajectory.numWaypoints() > 0 && timeAt(utime) > trajectory.times[trajectory.numWaypoints() - 1];
  }
};

/// A HUMAN_WRENCH: a force at a point of a link plus a torque, for a while.
struct TimedWrench {
  int64_t utime = 0;                          ///< µs, sender's idea of when it starts
  int64_t seq = 0;
  std::string link;                           ///< URDF link
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< in the link frame, m
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< world, N
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  ///< world, N·m
  double duration = 0.0;                      ///< s
};

}  // namespace phri
