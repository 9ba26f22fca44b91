#pragma once
/// @file
/// The INTERACTION message (lcmtypes/interaction_t.lcm) as a plain value: one sample of a
/// physical push as the torque monitor reports it.

#include <Eigen/Core>
#include <cstdint>

namespace phri {

/// One INTERACTION message.
struct InteractionEvent {
  enum class Phase : int8_t { kStart = 0, kOngoing = 1, kEnd = 2 };
  int64_t utime = 0;       ///< of the ARM_STATUS sample
  int64_t seq = 0;         ///< one per push, shared by its phases
  int64_t plan_id = -1;
  double trajectory_time = 0.0;
  Eigen::VectorXd u_h;     ///< external torque minus bias, N·m, the driver's sign
  Eigen::VectorXd q;
  Phase phase = Phase::kStart;
};

}  // namespace phri
