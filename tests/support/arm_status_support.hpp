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

}  // namespace phri::test
