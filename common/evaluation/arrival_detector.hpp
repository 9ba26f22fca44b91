#pragma once
/// @file
/// Says when the arm has finished a task: at the goal and still.

#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include <phri/messages/arm.hpp>

namespace phri {

struct ArrivalCriteria {
  double position_tolerance = 0.02;  ///< rad: every |q_i − goal_i| at most this
  double still_velocity = 0.02;      ///< rad/s: every |q̇_i| below this
  double hold = 0.5;                 ///< s both must hold without a break
};

/// Watches ARM_STATUS samples and reports the task finished once the arm has been within
/// `position_tolerance` of the goal configuration and still for `hold` seconds of message
/// time (utime only, so a replayed log gives the same answer). Continuous joints are compared
/// as given: the planner drives them to the goal's own value, not a 2π multiple of it.
class ArrivalDetector {
 public:
  /// Throws InputError for a non-finite goal or a criterion that is not positive.
  ArrivalDetector(Eigen::VectorXd goal, ArrivalCriteria criteria = {});

  /// One sample; returns true from the first sample at which the arm counts as arrived on.
  /// Samples of the wrong size, non-finite, or not newer than the last are ignored.
  bool observe(const ArmStatus& status);
  bool arrived() const { return arrived_at_.has_value(); }
  /// utime of the sample that completed the hold.
  std::optional<int64_t> arrivalUtime() const { return arrived_at_; }

 private:
  Eigen::VectorXd goal_;
  ArrivalCriteria criteria_;
  std::optional<int64_t> at_goal_since_;
  std::optional<int64_t> arrived_at_;
  int64_t last_utime_ = 0;
  bool seen_any_ = false;
};

}  // namespace phri
