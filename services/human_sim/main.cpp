// phri-human-sim: a simulated person who watches the arm and pushes it (HUMAN_WRENCH) when its
// motion is worse than they accept for their hidden θ*. Logic: phri::SimulatedHuman.
#include <lcm/lcm-cpp.hpp>

#include <phri/bus/lcm_arm.hpp>
#include <phri/config/sim_config.hpp>
#include <phri/util/error.hpp>
#include "service_support.hpp"

namespace phri {
namespace {

constexpr const char* kName = "phri-human-sim";

class HumanSimService {
 public:
  HumanSimService(const HumanSimServiceConfig& config, lcm::LCM& lcm)
      : config_(config), lcm_(lcm), human_(config.task.featureSet(), config.human), dof_(config.task.robot->dof()) {
    lcm.subscribe(config.channels("ARM_STATUS"), &HumanSimService::onStatus, this)->setQueueCapacity(1000);
    lcm.subscribe(config.channels("TRAJECTORY"), &HumanSimService::onTrajectory, this)->setQueueCapacity(100);
  }

  int run() {
    std::string theta;
    for (const auto& [name, w] : config_.human.theta_star) theta += fmt::format("{}{}={}", theta.empty() ? "" : ", ", name, w);
    spdlog::info("person{}: theta* {{{}}}, accepts cost <= {}; robot knows [{}]; seed {}",
                 config_.preset.empty() ? "" : " (" + config_.preset + ")", theta, config_.human.acceptable_cost,
                 fmt::join(config_.robot_knows, ", "), config_.human.seed);
    loop_.run(std::chrono::milliseconds(100));
    spdlog::info("stopping after {} pushes", human_.pushes().size());
    return 0;
  }

 private:
  void onTrajectory(const lcm::ReceiveBuffer*, const std::string& channel, const phri::trajectory_t* msg) {
    try {
      human_.setPlan(lcmio::fromLcm(*msg, dof_, channel));
    } catch (const InputError& e) {
      loop_.drop(channel, e.what());
    }
  }

  void onStatus(const lcm::ReceiveBuffer*, const std::string& channel, const phri::arm_status_t* msg) {
    ArmStatus status;
    try {
      status = lcmio::fromLcm(*msg, dof_, channel);
    } catch (const InputError& e) {
      return loop_.drop(channel, e.what());
    }
    const size_t before = human_.pushes().size();
    const auto wrench = human_.observe(status);
    if (human_.ignored()) return loop_.drop(channel, *human_.ignored());
    last_utime_ = status.utime;
    last_seq_ = status.seq;
    if (human_.pushes().size() > before) {
      const auto& p = human_.pushes().back();
      spdlog::info("push on plan {} at t = {:.2f} s (cost {:.3f}): force [{:.1f}, {:.1f}, {:.1f}] N, torque [{:.2f}, {:.2f}, {:.2f}] N·m",
                   p.plan_id, status.trajectory_time, p.cost, p.force.x(), p.force.y(), p.force.z(), p.torque.x(),
                   p.torque.y(), p.torque.z());
    }
    if (!wrench) return;
    const phri::human_wrench_t out = lcmio::toLcm(*wrench);
    lcm_.publish(config_.channels("HUMAN_WRENCH"), &out);
  }

  const HumanSimServiceConfig& config_;
  lcm::LCM& lcm_;
  SimulatedHuman human_;
  int dof_;
  int64_t last_utime_ = 0, last_seq_ = -1;
  service::ServiceLoop loop_{lcm_, kName, config_.channels("HEARTBEAT"), [this] {
    return service::ServiceLoop::Status{service::utimeOrWall(last_utime_), last_seq_, human_.pushing() ? "pushing" : "watching"};
  }};
};

}  // namespace
}  // namespace phri

int main(int argc, char** argv) {
  return phri::service::serviceMain<phri::HumanSimServiceConfig>(
      argc, argv, phri::kName, "a simulated person with a hidden objective who pushes the simulated arm",
      "deploy/config/human_sim.yaml", phri::loadHumanSimConfig,
      [](phri::HumanSimServiceConfig& config, lcm::LCM& lcm) { return phri::HumanSimService(config, lcm).run(); });
}
