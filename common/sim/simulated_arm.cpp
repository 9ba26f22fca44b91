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

int64_t stepOf(const SimulatedArmConfig& config) {
  if (!(config.physics_rate > 0.0) || !(config.status_rate > 0.0) || config.status_rate > config.physics_rate) {
    throw InputError("simulated arm", "need 0 < status_rate <= physics_rate");
  }
  return std::llround(1e6 / config.physics_rate);
}

}  // namespace

BulletBackend::BulletBackend(const RobotModel& model, const SimulatedArmConfig& config)
    : model_(model), config_(config), arm_(model, config.physics), fk_(model), step_us_(stepOf(config)), rng_(config.seed) {
  const int n = model.dof();
  config_.initial_q = orZero(config.initial_q, n, "initial_q");
  config_.sensor_noise = orZero(config.sensor_noise, n, "sensor noise");
  config_.sensor_bias = orZero(config.sensor_bias, n, "sensor bias");
  config_.measured_noise = orZero(config.measured_noise, n, "measured-torque noise");
  arm_.setState(config_.initial_q, Eigen::VectorXd::Zero(n));
  tau_ = Eigen::VectorXd::Zero(n);
}

std::optional<std::string> BulletBackend::applyWrench(const TimedWrench& wrench, int64_t now) {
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
  wrench_ = ActiveWrench{wrench, link, now + std::llround(wrench.duration * 1e6)};
  return std::nullopt;
}

Eigen::VectorXd BulletBackend::externalTorque(int64_t now) {
  const int n = model_.dof();
  if (!wrench_ || now >= wrench_->until) return Eigen::VectorXd::Zero(n);
  fk_.update(arm_.q());
  const Eigen::Vector3d point = fk_.linkPose(wrench_->link) * wrench_->wrench.point;
  fk_.worldPointJacobian(wrench_->link, point, jacobian_);
  Eigen::Matrix<double, 6, 1> w;
  w << wrench_->wrench.force, wrench_->wrench.torque;
  return jacobian_.transpose() * w;
}

JointState BulletBackend::readState() {
  // The stable PD predicts the step with the external torque, which the simulation knows.
  return JointState{arm_.q(), arm_.dq(), externalTorque(now_)};
}

JointTorques BulletBackend::readTorques() {
  const int n = model_.dof();
  std::normal_distribution<double> normal(0.0, 1.0);
  JointTorques t{tau_, externalTorque(now_) + config_.sensor_bias};
  for (int j = 0; j < n; ++j) {
    t.tau_measured[j] += config_.measured_noise[j] * normal(rng_);
    t.tau_external[j] += config_.sensor_noise[j] * normal(rng_);
  }
  return t;
}

void BulletBackend::advance(int64_t utime) {
  now_ = utime;
  if (wrench_ && utime < wrench_->until) {
    const Eigen::Vector3d point = arm_.linkPose(wrench_->link) * wrench_->wrench.point;
    arm_.addWrench(wrench_->link, point, wrench_->wrench.force, wrench_->wrench.torque);
  }
  arm_.step(1e-6 * static_cast<double>(step_us_), tau_);
  now_ = utime + step_us_;
}

DriverCoreConfig SimulatedArm::coreConfig(const SimulatedArmConfig& config) {
  DriverCoreConfig core;
  core.control = config.control;
  core.status_rate = config.status_rate;
  core.stable_pd = config.stable_pd;
  return core;
}

SimulatedArm::SimulatedArm(const RobotModel& model, const SimulatedArmConfig& config, int64_t start_utime,
                           ArmController::EventLog log)
    : model_(model), backend_(model, config), core_(model, backend_, coreConfig(config), std::move(log)), utime_(start_utime) {
  backend_.setTime(start_utime);
  core_.start(start_utime);
}

void SimulatedArm::step() {
  core_.tick(utime_);
  backend_.advance(utime_);
  utime_ += backend_.stepUs();
}

}  // namespace phri
