// phri-torque-monitor: ARM_STATUS → INTERACTION. Logic: phri::TorqueMonitor; this file wires
// config and LCM. Works the same behind the simulator or a hardware driver.
#include <lcm/lcm-cpp.hpp>

#include <phri/bus/lcm_arm.hpp>
#include <phri/config/sim_config.hpp>
#include <phri/util/error.hpp>
#include "service_support.hpp"

namespace phri {
namespace {

constexpr const char* kName = "phri-torque-monitor";

class TorqueMonitorService {
 public:
  TorqueMonitorService(const TorqueMonitorServiceConfig& config, lcm::LCM& lcm)
      : config_(config), lcm_(lcm), monitor_(config.dof, config.monitor) {
    lcm.subscribe(config.channels("ARM_STATUS"), &TorqueMonitorService::onStatus, this)->setQueueCapacity(1000);
  }

  int run() {
    service::Every heartbeat(std::chrono::milliseconds(1000));
    spdlog::info("watching {} ({} joints), bias {}", config_.channels("ARM_STATUS"), config_.dof,
                 monitor_.biasReady() ? "configured" : "measured at start");
    while (!service::stopRequested()) {
      lcm_.handleTimeout(100);
      if (heartbeat.due()) publishHeartbeat(phri::heartbeat_t::STATE_RUNNING);
    }
    spdlog::info("stopping: {} interactions, {} samples dropped", interactions_, dropped_);
    publishHeartbeat(phri::heartbeat_t::STATE_STOPPING);
    return 0;
  }

 private:
  void publishHeartbeat(int8_t state) {
    const std::string detail = monitor_.biasReady() ? (monitor_.inPush() ? "push" : "watching") : "measuring bias";
    const auto hb = lcmio::makeHeartbeat(last_utime_ ? last_utime_ : service::wallUtime(), kName, state, last_seq_, detail);
    lcm_.publish(config_.channels("HEARTBEAT"), &hb);
  }

  void onStatus(const lcm::ReceiveBuffer*, const std::string& channel, const phri::arm_status_t* msg) {
    TorqueMonitor::Result result;
    try {
      result = monitor_.process(lcmio::fromLcm(*msg, config_.dof, channel));
    } catch (const InputError& e) {
      result.dropped = e.what();
    }
    if (result.dropped) {
      // At 100 Hz a broken driver would flood the log: the first few, then every 1000th.
      if (dropped_++ < 10 || dropped_ % 1000 == 0) spdlog::warn("dropped ({} so far): {}", dropped_, *result.dropped);
      return;
    }
    const bool was_ready = bias_logged_;
    if (!was_ready && monitor_.biasReady()) {
      bias_logged_ = true;
      spdlog::info("bias [{:.3f}] N·m", fmt::join(monitor_.bias().data(), monitor_.bias().data() + config_.dof, ", "));
    }
    last_utime_ = msg->utime;
    last_seq_ = msg->seq;
    if (!result.event) return;
    const phri::interaction_t out = lcmio::toLcm(*result.event);
    lcm_.publish(config_.channels("INTERACTION"), &out);
    if (result.event->phase != InteractionEvent::Phase::kOngoing) {
      const bool start = result.event->phase == InteractionEvent::Phase::kStart;
      if (start) ++interactions_;
      spdlog::info("interaction {} {} on plan {} at t = {:.2f} s, |u_H| = {:.2f} N·m", result.event->seq,
                   start ? "start" : "end", result.event->plan_id, result.event->trajectory_time, result.event->u_h.norm());
    }
  }

  const TorqueMonitorServiceConfig& config_;
  lcm::LCM& lcm_;
  TorqueMonitor monitor_;
  int64_t last_utime_ = 0, last_seq_ = -1, dropped_ = 0, interactions_ = 0;
  bool bias_logged_ = false;
};

}  // namespace
}  // namespace phri

int main(int argc, char** argv) {
  return phri::service::serviceMain<phri::TorqueMonitorServiceConfig>(
      argc, argv, phri::kName, "turns ARM_STATUS joint torques into INTERACTION events",
      "deploy/config/torque_monitor.yaml", phri::loadTorqueMonitorConfig,
      [](phri::TorqueMonitorServiceConfig& config, lcm::LCM& lcm) { return phri::TorqueMonitorService(config, lcm).run(); });
}
