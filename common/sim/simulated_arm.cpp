#include <phri/sim/simulated_arm.hpp>

#include <fmt/format.h>

#include <cmath>

#include <phri/util/error.hpp>

namespace phri {
namespace {

Eigen::VectorXd orZero(const Eigen::VectorXd& v, int n, const char* what) {
  if (!v.size()) return Eigen::VectorXd::Zero(n);
  if (v.size() != n) throw InputError("simulated arm", fmt::format("{} needs {} values, has {}", what, n, v.size()));
  return v;
}

ArmControllerConfig withPeriod(const SimulatedArmConfig& config) {
  ArmControllerConfig control = config.control;
  if (config.stable_pd && config.physics_rate > 0.0) control.control_period = 1.0 / config.physics_rate;
  return control;
}

}  // namespace

SimulatedArm::SimulatedArm(const RobotModel& model, const SimulatedArmConfig& config, int64_t start_utime,
                           ArmController::EventLog log)
    : model_(model),
      config_(config),
      arm_(model, config.physics),
      controller_(model, withPeriod(config), std::move(log)),
      fk_(model),
      utime_(start_utime),
      rng_(config.seed) {
  const int n = model.dof();
  if (!(config.physics_rate > 0.0) || !(config.status_rate > 0.0) || config.status_rate > config.physics_rate) {
    throw InputError("simulated arm", "need 0 < status_rate <= physics_rate");
  }
  step_us_ = std::llround(1e6 / config.physics_rate);
  status_divider_ = std::max<int64_t>(1, std::llround(config.physics_rate / config.status_rate));
  config_.initial_q = orZero(config.initial_q, n, "initial_q");
  config_.sensor_noise = orZero(config.sensor_noise, n, "sensor noise");
  config_.sensor_bias = orZero(config.sensor_bias, n, "sensor bias");
  config_.measured_noise = orZero(config.measured_noise, n, "measured-torque noise");
  arm_.setState(config_.initial_q, Eigen::VectorXd::Zero(n));
  controller_.reset(utime_, config_.initial_q);
  last_tau_ = Eigen::VectorXd::Zero(n);
}

std::optional<std::string> SimulatedArm::applyWrench(const TimedWrench& wrench) {
  const int link = model_.findLink(wrench.link);
  if (link < 0) return fmt::format("wrench {}: no link '{}'", wrench.seq, wrench.link);
  if (!wrench.point.allFinite() || !wrench.force.allFinite() || !wrench.torque.allFinite() ||
      !std::isfinite(wrench.duration) || wrench.duration < 0.0) {
    return fmt::format("wrench {}: non-finite value or negative duration", wrench.seq);
  }
  if (wrench_ && wrench.utime < wrench_->wrench.utime) {
    return fmt::format("wrench {}: out of order (utime {} before {})", wrench.seq, wrench.utime, wrench_->wrench.utime);
  }
  // Applied from its arrival on the driver's clock: in lockstep the sender's clock is not ours.
  wrench_ = ActiveWrench{wrench, link, utime_ + std::llround(wrench.duration * 1e6)};
  return std::nullopt;
}

Eigen::VectorXd SimulatedArm::externalTorque() {
  const int n = model_.dof();
  if (!wrench_ || utime_ >= wrench_->until) return Eigen::VectorXd::Zero(n);
  fk_.update(arm_.q());
  const Eigen::Vector3d point = fk_.linkPose(wrench_->link) * wrench_->wrench.point;
  fk_.worldPointJacobian(wrench_->link, point, jacobian_);
  Eigen::Matrix<double, 6, 1> w;
  w << wrench_->wrench.force, wrench_->wrench.torque;
  return jacobian_.transpose() * w;
}

void SimulatedArm::step() {
  const Eigen::VectorXd q = arm_.q(), dq = arm_.dq();
  // The stable PD predicts the step with the external torque, which the simulation knows.
  last_tau_ = controller_.update(utime_, q, dq, config_.stable_pd ? externalTorque() : Eigen::VectorXd());
  if (wrench_ && utime_ < wrench_->until) {
    const Eigen::Vector3d point = arm_.linkPose(wrench_->link) * wrench_->wrench.point;
    arm_.addWrench(wrench_->link, point, wrench_->wrench.force, wrench_->wrench.torque);
  }
  arm_.step(1e-6 * static_cast<double>(step_us_), last_tau_);
  utime_ += step_us_;
  ++step_count_;
}

ArmStatus SimulatedArm::status() {
  const int n = model_.dof();
  std::normal_distribution<double> normal(0.0, 1.0);
  ArmStatus s;
  s.utime = utime_;
  s.seq = seq_++;
  s.q = arm_.q();
  s.dq = arm_.dq();
  s.tau_measured = last_tau_;
  s.tau_external = externalTorque() + config_.sensor_bias;
  for (int j = 0; j < n; ++j) {
    s.tau_measured[j] += config_.measured_noise[j] * normal(rng_);
    s.tau_external[j] += config_.sensor_noise[j] * normal(rng_);
  }
  s.mode = controller_.mode();
  s.plan_id = controller_.planId();
  s.trajectory_time = controller_.trajectoryTime(utime_);
  return s;
}

}  // namespace phri
