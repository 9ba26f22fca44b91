#include <phri/driver/torque_monitor.hpp>

#include <fmt/format.h>

#include <cmath>

#include <phri/util/error.hpp>

namespace phri {

TorqueMonitor::TorqueMonitor(int dof, TorqueMonitorConfig config) : dof_(dof), config_(std::move(config)) {
  const char* where = "torque monitor";
  if (config_.thresholds.size() != dof) throw InputError(where, fmt::format("thresholds need {} values", dof));
  schema::check(config_, where);  // the rules its visit() declares, as a config file gets them
  bias_sum_ = Eigen::VectorXd::Zero(dof);
  bias_ready_ = config_.bias.size() == dof;
  bias_ = bias_ready_ ? config_.bias : Eigen::VectorXd::Zero(dof);
}

std::optional<std::string> TorqueMonitor::check(const ArmStatus& s) const {
  const auto bad = [&](const Eigen::VectorXd& v, const char* name) -> std::optional<std::string> {
    if (v.size() != dof_) return fmt::format("status {}: {} has {} values, expected {}", s.seq, name, v.size(), dof_);
    if (!v.allFinite()) return fmt::format("status {}: {} is not finite", s.seq, name);
    return std::nullopt;
  };
  if (auto r = bad(s.q, "q")) return r;
  if (auto r = bad(s.dq, "dq")) return r;
  if (auto r = bad(s.tau_external, "tau_external")) return r;
  if (s.mode == ArmMode::kTracking && !std::isfinite(s.trajectory_time)) {
    return fmt::format("status {}: trajectory_time is not finite", s.seq);
  }
  return std::nullopt;
}

InteractionEvent TorqueMonitor::makeEvent(const ArmStatus& s, const Eigen::VectorXd& u, InteractionEvent::Phase phase) const {
  InteractionEvent e;
  e.utime = s.utime;
  e.seq = seq_;
  e.plan_id = plan_id_;
  e.trajectory_time = trajectory_time_;
  e.u_h = u;
  e.q = s.q;
  e.phase = phase;
  return e;
}

TorqueMonitor::Result TorqueMonitor::process(const ArmStatus& s) {
  Result result;
  if (auto reason = check(s)) {
    result.dropped = reason;
    return result;
  }
  if (auto reason = clock_.admit(s.utime)) {
    result.dropped = fmt::format("status {}: {}", s.seq, *reason);
    return result;
  }
  if (!bias_ready_) {
    if (s.dq.cwiseAbs().maxCoeff() < config_.still_velocity) {
      bias_sum_ += s.tau_external;
      if (++bias_count_ == config_.bias_samples) {
        bias_ = bias_sum_ / bias_count_;
        bias_ready_ = true;
      }
    } else {  // moving: what was gathered may hold dynamics, start over
      bias_sum_.setZero();
      bias_count_ = 0;
    }
    return result;
  }
  const Eigen::VectorXd u = s.tau_external - bias_;
  // A plan anchored in the future is not executing yet: there is no trajectory time to deform at.
  const bool executing = s.mode == ArmMode::kTracking && s.plan_id >= 0 && s.trajectory_time >= 0.0;
  const Eigen::ArrayXd ratio = u.cwiseAbs().array() / config_.thresholds.array();
  if (!executing) {
    above_ = below_ = 0;
    if (active_) {
      active_ = false;
      result.event = makeEvent(s, u, InteractionEvent::Phase::kEnd);
    }
    return result;
  }
  if (!active_) {
    above_ = (ratio > 1.0).any() ? above_ + 1 : 0;
    if (above_ >= config_.start_samples) {
      active_ = true;
      below_ = 0;
      ++seq_;
      plan_id_ = s.plan_id;
      trajectory_time_ = s.trajectory_time;
      result.event = makeEvent(s, u, InteractionEvent::Phase::kStart);
    }
    return result;
  }
  plan_id_ = s.plan_id;
  trajectory_time_ = s.trajectory_time;
  below_ = (ratio < config_.release_fraction).all() ? below_ + 1 : 0;
  if (below_ >= config_.end_samples) {
    active_ = false;
    above_ = 0;
    result.event = makeEvent(s, u, InteractionEvent::Phase::kEnd);
  } else {
    result.event = makeEvent(s, u, InteractionEvent::Phase::kOngoing);
  }
  return result;
}

}  // namespace phri
