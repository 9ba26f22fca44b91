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
    spdlog::info("watching {} ({} joints), bias {}", config_.channels("ARM_STATUS"), config_.dof,
                 monitor_.biasReady() ? "configured" : "measured at start");
    loop_.run(std::chrono::milliseconds(100));
    spdlog::info("stopping: {} interactions, {} samples dropped", interactions_, loop_.dropped());
    return 0;
  }

 private:
  void onStatus(const lcm::ReceiveBuffer*, const std::string& channel, const phri::arm_status_t* msg) {
    TorqueMonitor::Result result;
    try {
      result = monitor_.process(lcmio::fromLcm(*msg, config_.dof, channel));
    } catch (const InputError& e) {
      result.dropped = e.what();
    }
    if (result.dropped) return loop_.drop(channel, *result.dropped);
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
  int64_t last_utime_ = 0, last_seq_ = -1, interactions_ = 0;
  bool bias_logged_ = false;
  service::ServiceLoop loop_{lcm_, kName, config_.channels("HEARTBEAT"), [this] {
    const char* detail = monitor_.biasReady() ? (monitor_.inPush() ? "push" : "watching") : "measuring bias";
    return service::ServiceLoop::Status{service::utimeOrWall(last_utime_), last_seq_, detail};
  }};
};

}  // namespace
}  // namespace phri

int main(int argc, char** argv) {
  return phri::service::serviceMain<phri::TorqueMonitorServiceConfig>(
      argc, argv, phri::kName, "turns ARM_STATUS joint torques into INTERACTION events",
      "deploy/config/torque_monitor.yaml", phri::loadTorqueMonitorConfig,
      [](phri::TorqueMonitorServiceConfig& config, lcm::LCM& lcm) { return phri::TorqueMonitorService(config, lcm).run(); });
}
