#include <phri/driver/driver_core.hpp>

#include <fmt/format.h>

#include <cmath>

#include <phri/util/error.hpp>

namespace phri {
namespace {

ArmControllerConfig withPeriod(const DriverCoreConfig& config, const ArmHardware& hardware) {
  ArmControllerConfig control = config.control;
  if (config.stable_pd && hardware.commandMode() == CommandMode::kTorque) control.control_period = hardware.controlPeriod();
  return control;
}

}  // namespace

DriverCore::DriverCore(const RobotModel& model, ArmHardware& hardware, DriverCoreConfig config, ArmController::EventLog log)
    : model_(model),
      hardware_(hardware),
      config_(std::move(config)),
      controller_(model, withPeriod(config_, hardware), std::move(log)) {
  const double period = hardware.controlPeriod();
  if (!(period > 0.0) || !(config_.status_rate > 0.0) || config_.status_rate * period > 1.0 + 1e-9) {
    throw InputError("arm driver", fmt::format("need a control period > 0 and a status rate ≤ the control rate "
                                               "(period {} s, status {} Hz)", period, config_.status_rate));
  }
  period_us_ = std::llround(1e6 * period);
  status_divider_ = std::max<int64_t>(1, std::llround(1.0 / (config_.status_rate * period)));
}

void DriverCore::start(int64_t utime) {
  controller_.reset(utime, hardware_.readState().q);
  ticks_ = 0;
}

void DriverCore::tick(int64_t now) {
  const JointState state = hardware_.readState();
  if (hardware_.commandMode() == CommandMode::kTorque) {
    hardware_.write(controller_.update(now, state.q, state.dq, config_.stable_pd ? state.external_prediction : Eigen::VectorXd()));
  } else {
    hardware_.write(controller_.velocityCommand(now, state.q, state.dq));
  }
  limited_ |= controller_.takeLimited();
  ++ticks_;
}

ArmStatus DriverCore::status(int64_t now) {
  const JointState state = hardware_.readState();
  JointTorques torques = hardware_.readTorques();
  ArmStatus s;
  s.utime = now;
  s.seq = seq_++;
  s.q = state.q;
  s.dq = state.dq;
  s.tau_measured = std::move(torques.tau_measured);
  s.tau_external = std::move(torques.tau_external);
  if (config_.control.test_faults.flip_torque_sign) s.tau_external = -s.tau_external;
  s.mode = controller_.mode();
  s.plan_id = controller_.planId();
  s.trajectory_time = controller_.trajectoryTime(now);
  s.limited = limited_ | controller_.takeLimited();
  limited_ = 0;
  s.refused_plan_id = controller_.refusedPlanId();
  s.reason = controller_.reason();
  return s;
}

std::optional<std::string> DriverCore::offerPlan(const TimedPlan& plan, int64_t now) {
  return controller_.offerPlan(plan, now, hardware_.readState().q);
}

void DriverCore::refusePlan(const std::string& reason) { controller_.refuse(reason, hardware_.readState().q); }

void DriverCore::setEstop(bool engage, int64_t now, const std::string& why) {
  controller_.setEstop(engage, now, hardware_.readState().q, why);
}

}  // namespace phri
