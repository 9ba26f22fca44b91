#pragma once
/// @file
/// The pieces of `phri driver-check` that need no bus: the probe plans it sends a driver under
/// test, and the figures it reads off the driver's ARM_STATUS samples. Each probe plan that a
/// driver must refuse starts by holding the arm still for `hold` seconds and only then breaks
/// the contract, so a driver that wrongly accepts it does not move before the check has
/// replaced it with a plan that holds (docs/driver-contract.md, "Checking a driver").

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <phri/messages/arm.hpp>
#include <phri/robot/robot_model.hpp>

namespace phri::conformance {

/// The outcome of one contract clause, with the figure that decided it.
struct ClauseResult {
  enum class Verdict { kPass, kFail, kNotChecked };
  std::string clause;    ///< e.g. "status rate"
  Verdict verdict = Verdict::kNotChecked;
  std::string measured;  ///< what was seen, with units
  std::string expected;  ///< the rule it was held to
};
const char* toString(ClauseResult::Verdict verdict);

/// Stays at `q` for `duration` s from `start_utime` (waypoints every second).
TimedPlan holdPlan(int64_t plan_id, int64_t start_utime, const Eigen::VectorXd& q, double duration);

/// Out and back on `joint` by `amplitude` rad (toward the side with room inside its position
/// limits) at `speed_fraction` of its velocity limit, after `hold` s at `q`. Inside every limit.
TimedPlan excursionPlan(const RobotModel& model, int64_t plan_id, int64_t start_utime, const Eigen::VectorXd& q,
                        int joint, double amplitude, double speed_fraction, double hold = 0.0);

/// Holds `hold` s, then moves `joint` by 0.05 rad at 1.5× its velocity limit: a driver must
/// refuse it. Throws InputError when the joint has no velocity limit.
TimedPlan tooFastPlan(const RobotModel& model, int64_t plan_id, int64_t start_utime, const Eigen::VectorXd& q,
                      int joint, double hold);

/// Holds `hold` s, then moves the first joint with position limits to 0.05 rad beyond the
/// nearer limit at half its velocity limit: a driver must refuse it. nullopt when no joint has
/// position limits.
std::optional<TimedPlan> beyondLimitPlan(const RobotModel& model, int64_t plan_id, int64_t start_utime,
                                         const Eigen::VectorXd& q, double hold);

/// ARM_STATUS timing: median period and the spread around it, from the driver's utimes.
struct RateFigures {
  int samples = 0;
  double rate = 0.0;          ///< Hz, 1 / median period
  double p99_jitter = 0.0;    ///< s, 99th percentile of |period − median period|
  bool monotonic = true;      ///< every utime later than the one before
  int seq_gaps = 0;           ///< statuses missing by seq (lost on the way), not a contract breach
};
RateFigures statusRate(const std::vector<ArmStatus>& statuses);

/// Largest |q − q_ref| over the statuses, any joint, rad.
double maxDrift(const std::vector<ArmStatus>& statuses, const Eigen::VectorXd& q_ref);

/// Largest |q − plan position| over the statuses that track `plan`, rad; nullopt when none does.
std::optional<double> trackingError(const std::vector<ArmStatus>& statuses, const TimedPlan& plan);

/// cos of the angle between `measured` and `expected` (0 when either is zero).
double cosine(const Eigen::VectorXd& measured, const Eigen::VectorXd& expected);

}  // namespace phri::conformance
