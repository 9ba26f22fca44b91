#pragma once
// Helpers shared by the tests that read arm status samples (arrival, run summaries, run logs).
#include <Eigen/Core>
#include <cstdint>

#include <phri/messages/arm.hpp>

namespace phri::test {

inline ArmStatus sample(int64_t utime, const Eigen::VectorXd& q, double speed = 0.0) {
  ArmStatus s;
  s.utime = utime;
  s.q = q;
  s.dq = Eigen::VectorXd::Constant(q.size(), speed);
  s.tau_measured = s.tau_external = Eigen::VectorXd::Zero(q.size());
  return s;
}

/// Status i of an arm tracking `plan` (id `plan_id`, started at utime 0) exactly, at 100 Hz.
inline ArmStatus trackingSample(const Trajectory& plan, int i, int64_t plan_id = 1) {
  ArmStatus s = sample(10'000 * static_cast<int64_t>(i), plan.positionAt(0.01 * i));
  s.seq = i;
  s.trajectory_time = 0.01 * i;
  s.mode = ArmMode::kTracking;
  s.plan_id = plan_id;
  return s;
}

}  // namespace phri::test
