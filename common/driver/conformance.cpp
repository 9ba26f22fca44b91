#include <phri/driver/conformance.hpp>

#include <algorithm>
#include <cmath>

#include <phri/util/error.hpp>

namespace phri::conformance {
namespace {

/// A plan through `points` (time s, configuration) in order.
TimedPlan planThrough(const RobotModel& model, int64_t plan_id, int64_t start_utime,
                      const std::vector<std::pair<double, Eigen::VectorXd>>& points) {
  TimedPlan plan;
  plan.plan_id = plan_id;
  plan.start_utime = start_utime;
  plan.trajectory.joint_names = model.movableJointNames();
  plan.trajectory.times.resize(static_cast<Eigen::Index>(points.size()));
  plan.trajectory.waypoints.resize(static_cast<Eigen::Index>(points.size()), model.dof());
  for (size_t k = 0; k < points.size(); ++k) {
    plan.trajectory.times[static_cast<Eigen::Index>(k)] = points[k].first;
    plan.trajectory.waypoints.row(static_cast<Eigen::Index>(k)) = points[k].second.transpose();
  }
  return plan;
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const size_t index = std::min(values.size() - 1, static_cast<size_t>(std::ceil(p / 100.0 * static_cast<double>(values.size()))) - 1);
  return values[index];
}

}  // namespace

const char* toString(ClauseResult::Verdict verdict) {
  switch (verdict) {
    case ClauseResult::Verdict::kPass: return "PASS";
    case ClauseResult::Verdict::kFail: return "FAIL";
    case ClauseResult::Verdict::kNotChecked: return "NOT CHECKED";
  }
  return "?";
}

TimedPlan holdPlan(int64_t plan_id, int64_t start_utime, const Eigen::VectorXd& q, double duration) {
  TimedPlan plan;
  plan.plan_id = plan_id;
  plan.start_utime = start_utime;
  const int steps = std::max(1, static_cast<int>(std::ceil(duration)));
  plan.trajectory.times = Eigen::VectorXd::LinSpaced(steps + 1, 0.0, duration);
  plan.trajectory.waypoints = q.transpose().replicate(steps + 1, 1);
  return plan;
}

TimedPlan excursionPlan(const RobotModel& model, int64_t plan_id, int64_t start_utime, const Eigen::VectorXd& q,
                        int joint, double amplitude, double speed_fraction, double hold) {
  const JointLimits& limits = model.movableJoint(joint).limits;
  const double room_up = limits.has_position_limits ? limits.upper - q[joint] : INFINITY;
  Eigen::VectorXd out = q;
  out[joint] += room_up > 2.0 * amplitude ? amplitude : -amplitude;
  const double speed = speed_fraction * (limits.velocity > 0.0 ? limits.velocity : 1.0);
  const double leg = amplitude / speed;
  std::vector<std::pair<double, Eigen::VectorXd>> points{{0.0, q}};
  if (hold > 0.0) points.emplace_back(hold, q);
  points.emplace_back(hold + leg, out);
  points.emplace_back(hold + 2.0 * leg, q);
  return planThrough(model, plan_id, start_utime, points);
}

TimedPlan tooFastPlan(const RobotModel& model, int64_t plan_id, int64_t start_utime, const Eigen::VectorXd& q,
                      int joint, double hold) {
  const JointLimits& limits = model.movableJoint(joint).limits;
  if (!(limits.velocity > 0.0)) throw InputError("driver check", "joint " + std::to_string(joint + 1) + " has no velocity limit");
  constexpr double kStep = 0.05;  // rad: small, so even a driver that takes it barely moves
  Eigen::VectorXd moved = q;
  const double room_up = limits.has_position_limits ? limits.upper - q[joint] : INFINITY;
  moved[joint] += room_up > 2.0 * kStep ? kStep : -kStep;
  const double dt = kStep / (1.5 * limits.velocity);
  return planThrough(model, plan_id, start_utime, {{0.0, q}, {hold, q}, {hold + dt, moved}, {hold + dt + 1.0, moved}});
}

std::optional<TimedPlan> beyondLimitPlan(const RobotModel& model, int64_t plan_id, int64_t start_utime,
                                         const Eigen::VectorXd& q, double hold) {
  for (int j = 0; j < model.dof(); ++j) {
    const JointLimits& limits = model.movableJoint(j).limits;
    if (!limits.has_position_limits) continue;
    const bool upper = limits.upper - q[j] <= q[j] - limits.lower;
    Eigen::VectorXd beyond = q;
    beyond[j] = upper ? limits.upper + 0.05 : limits.lower - 0.05;
    const double speed = 0.5 * (limits.velocity > 0.0 ? limits.velocity : 1.0);
    const double travel = std::abs(beyond[j] - q[j]) / speed;
    return planThrough(model, plan_id, start_utime, {{0.0, q}, {hold, q}, {hold + travel, beyond}, {hold + travel + 1.0, beyond}});
  }
  return std::nullopt;
}

RateFigures statusRate(const std::vector<ArmStatus>& statuses) {
  RateFigures figures;
  figures.samples = static_cast<int>(statuses.size());
  std::vector<double> periods;
  for (size_t i = 1; i < statuses.size(); ++i) {
    const int64_t dt = statuses[i].utime - statuses[i - 1].utime;
    if (dt <= 0) figures.monotonic = false;
    const int64_t dseq = statuses[i].seq - statuses[i - 1].seq;
    if (dseq > 1) figures.seq_gaps += static_cast<int>(dseq - 1);
    // A lost status doubles one period: divide it over the statuses it spans.
    periods.push_back(1e-6 * static_cast<double>(dt) / static_cast<double>(std::max<int64_t>(1, dseq)));
  }
  if (periods.empty()) return figures;
  const double median = percentile(periods, 50.0);
  figures.rate = median > 0.0 ? 1.0 / median : 0.0;
  std::vector<double> jitter;
  for (double p : periods) jitter.push_back(std::abs(p - median));
  figures.p99_jitter = percentile(jitter, 99.0);
  return figures;
}

double maxDrift(const std::vector<ArmStatus>& statuses, const Eigen::VectorXd& q_ref) {
  double drift = 0.0;
  for (const ArmStatus& s : statuses) {
    if (s.q.size() == q_ref.size()) drift = std::max(drift, (s.q - q_ref).cwiseAbs().maxCoeff());
  }
  return drift;
}

std::optional<double> trackingError(const std::vector<ArmStatus>& statuses, const TimedPlan& plan) {
  std::optional<double> error;
  for (const ArmStatus& s : statuses) {
    if (s.mode != ArmMode::kTracking || s.plan_id != plan.plan_id) continue;
    const double e = (s.q - plan.trajectory.positionAt(plan.timeAt(s.utime))).cwiseAbs().maxCoeff();
    error = std::max(error.value_or(0.0), e);
  }
  return error;
}

double cosine(const Eigen::VectorXd& measured, const Eigen::VectorXd& expected) {
  const double norms = measured.norm() * expected.norm();
  return norms > 0.0 ? measured.dot(expected) / norms : 0.0;
}

}  // namespace phri::conformance
