#include <phri/evaluation/arrival_detector.hpp>

#include <cmath>
#include <string>

#include <phri/util/error.hpp>

namespace phri {

ArrivalDetector::ArrivalDetector(Eigen::VectorXd goal, ArrivalCriteria criteria)
    : goal_(std::move(goal)), criteria_(criteria) {
  if (goal_.size() == 0 || !goal_.allFinite()) throw InputError("arrival goal", "must be a finite joint configuration");
  if (!(criteria_.position_tolerance > 0.0) || !(criteria_.still_velocity > 0.0) || !(criteria_.hold >= 0.0)) {
    throw InputError("arrival criteria", "tolerance and still velocity must be > 0 and hold >= 0");
  }
}

bool ArrivalDetector::observe(const ArmStatus& status) {
  if (arrived_at_) return true;
  if (status.q.size() != goal_.size() || status.dq.size() != goal_.size() || !status.q.allFinite() ||
      !status.dq.allFinite() || (seen_any_ && status.utime <= last_utime_)) {
    return false;
  }
  seen_any_ = true;
  last_utime_ = status.utime;
  const bool at_goal = (status.q - goal_).cwiseAbs().maxCoeff() <= criteria_.position_tolerance &&
                       status.dq.cwiseAbs().maxCoeff() < criteria_.still_velocity;
  if (!at_goal) {
    at_goal_since_.reset();
    return false;
  }
  if (!at_goal_since_) at_goal_since_ = status.utime;
  if (status.utime - *at_goal_since_ >= std::llround(criteria_.hold * 1e6)) arrived_at_ = status.utime;
  return arrived_at_.has_value();
}

}  // namespace phri
