// phri-arm-sim: the Bullet simulation of the arm behind the arm-driver LCM contract
// (docs/driver-contract.md). Logic: phri::SimulatedArm; this file wires config and LCM.
#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cmath>

#include <phri/bus/lcm_arm.hpp>
#include <phri/config/sim_config.hpp>
#include <phri/formats/state_file.hpp>
#include <phri/sim/arm_rest.hpp>
#include <phri/sim/realtime_pacer.hpp>
#include <phri/util/error.hpp>
#include "command_auth_support.hpp"
#include "service_support.hpp"

namespace phri {
namespace {

constexpr const char* kName = "phri-arm-sim";

class ArmSimService {
 public:
  ArmSimService(const ArmSimServiceConfig& config, lcm::LCM& lcm, int64_t start_utime, StateFile& rest_file)
      : config_(config),
        rest_file_(rest_file),
        lcm_(lcm),
        arm_(*config.robot, config.arm, start_utime, [](const std::string& m) { spdlog::info("{}", m); }),
        names_(config.robot->movableJointNames()) {
    const Channels& ch = config.channels;
    for (auto* sub : {lcm.subscribe(ch("TRAJECTORY"), &ArmSimService::onTrajectory, this),
                      lcm.subscribe(ch("HUMAN_WRENCH"), &ArmSimService::onWrench, this),
                      lcm.subscribe(ch("ESTOP"), &ArmSimService::onEstop, this),
                      lcm.subscribe(ch("HEARTBEAT"), &ArmSimService::onHeartbeat, this)}) {
      sub->setQueueCapacity(1000);  // LCM's 30 would silently drop wrench bursts
    }
  }

  int run() {
    if (const DriverTestFaults& f = config_.arm.control.test_faults; f.any()) {
      spdlog::warn("TEST FAULTS: this driver breaks its contract on purpose ({}{}); never use it on a real arm",
                   f.ignore_plan_limits ? "plans outside the limits accepted " : "",
                   f.flip_torque_sign ? "tau_external sign flipped" : "");
    }
    if (gate_.enabled()) spdlog::info("executing only TRAJECTORY and ESTOP releases signed with the key in {}", config_.auth_key_file);
    const bool realtime = config_.clock == ArmSimServiceConfig::Clock::kRealtime;
    RealtimePacer pacer(std::chrono::nanoseconds(
        static_cast<int64_t>(std::llround(1e3 * static_cast<double>(arm_.stepPeriodUs()) / config_.time_scale))));
    const int64_t start = arm_.utime();
    const auto wall_start = std::chrono::steady_clock::now();
    int64_t steps = 0;
    if (realtime && config_.time_scale != 1.0) spdlog::info("simulated time runs at {:g}× the wall clock", config_.time_scale);
    spdlog::info("{} clock, {:.0f} Hz physics, {:.0f} Hz status on {}", realtime ? "real-time" : "lockstep",
                 config_.arm.physics_rate, config_.arm.status_rate, config_.channels("ARM_STATUS"));
    while (!service::stopRequested()) {
      // Real time: messages every 1 ms step. Lockstep: once per status period, because the poll
      // system call would otherwise cost more than the physics; that is the same 10 ms of sim
      // time a hardware driver's status loop gives.
      if (realtime || arm_.statusDue()) {
        while (lcm_.handleTimeout(0) > 0) {
        }
      }
      arm_.step();
      ++steps;
      if (arm_.statusDue()) {
        const ArmStatus status = arm_.status();
        const phri::arm_status_t msg = lcmio::toLcm(status, names_);
        lcm_.publish(config_.channels("ARM_STATUS"), &msg);
        if (rest_file_.enabled() && status.seq % 10 == 0) saveRest(status);
      }
      loop_.tick();
      if (config_.run_for > 0.0 && 1e-6 * static_cast<double>(arm_.utime() - start) >= config_.run_for) break;
      if (realtime) pacer.wait();
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    const double sim = 1e-6 * static_cast<double>(arm_.utime() - start);
    spdlog::info("stopping after {} steps: {:.3f} s simulated in {:.3f} s wall, real-time factor {:.2f}", steps, sim,
                 wall, wall > 0 ? sim / wall : 0.0);
    if (realtime) {
      spdlog::info("step lateness p50 {:.1f} us, p99 {:.1f} us, max {:.1f} us, {} ticks skipped", pacer.percentile(50) / 1e3,
                   pacer.percentile(99) / 1e3, pacer.percentile(100) / 1e3, pacer.skipped());
    }
    loop_.finish();
    return 0;
  }

 private:
  void onTrajectory(const lcm::ReceiveBuffer* buffer, const std::string& channel, const phri::trajectory_t* msg) {
    if (auto refused = gate_.refusal(buffer, channel)) return loop_.reject(channel, *refused);
    try {
      const TimedPlan plan = lcmio::fromLcm(*msg, arm_.model().dof(), channel);
      if (auto reason = arm_.offerPlan(plan)) {
        loop_.reject(channel, *reason);
      } else {
        last_seq_ = plan.plan_id;
      }
    } catch (const InputError& e) {
      loop_.reject(channel, e.what());
      arm_.refusePlan(e.what());
    }
  }
  void onWrench(const lcm::ReceiveBuffer*, const std::string& channel, const phri::human_wrench_t* msg) {
    try {
      if (auto reason = arm_.applyWrench(lcmio::fromLcm(*msg, channel))) loop_.drop(channel, *reason);
    } catch (const InputError& e) {
      loop_.drop(channel, e.what());
    }
  }
  void onEstop(const lcm::ReceiveBuffer* buffer, const std::string& channel, const phri::estop_t* msg) {
    const auto request = lcmio::fromLcm(*msg, channel);
    // Stopping never needs a key; releasing the latch does.
    if (!request.engage) {
      if (auto refused = gate_.refusal(buffer, channel)) return loop_.reject(channel, *refused);
    }
    arm_.setEstop(request.engage, request.source + ": " + request.reason);
  }
  void onHeartbeat(const lcm::ReceiveBuffer*, const std::string&, const phri::heartbeat_t* msg) {
    if (msg->name == config_.commander && msg->state != phri::heartbeat_t::STATE_STOPPING) arm_.commandAlive();
  }

  void saveRest(const ArmStatus& status) {
    const bool failing = rest_file_.writeError().has_value();
    if (auto error = rest_file_.save(armRestText(ArmRest{status.utime, status.q}))) {
      if (!failing) spdlog::error("arm state not saved: {}", *error);
    } else if (failing) {
      spdlog::info("arm state saved again to {}", rest_file_.path());
    }
  }

  const ArmSimServiceConfig& config_;
  StateFile& rest_file_;
  lcm::LCM& lcm_;
  SimulatedArm arm_;
  std::vector<std::string> names_;
  int64_t last_seq_ = -1;
  service::CommandGate gate_{lcm_, config_.auth_key_file, config_.auth_max_age,
                             {config_.channels("TRAJECTORY"), config_.channels("ESTOP")}, [this] { return arm_.utime(); }};
  service::ServiceLoop loop_{lcm_, kName, config_.channels("HEARTBEAT"), [this] {
    return service::ServiceLoop::Status{arm_.utime(), last_seq_, toString(arm_.controller().mode())};
  }};
};

}  // namespace
}  // namespace phri

int main(int argc, char** argv) {
  std::string clock;
  double run_for = -1.0, time_scale = 0.0;
  const auto add_options = [&](CLI::App& app) {
    app.add_option("--clock", clock, "override the config's clock")->check(CLI::IsMember({"realtime", "lockstep"}));
    app.add_option("--run-for", run_for, "override the config's run_for, sim s (0: until a signal)")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--time-scale", time_scale, "override the config's time_scale (real-time clock)")
        ->check(CLI::PositiveNumber);
  };
  const auto adjust = [&](phri::ArmSimServiceConfig& config) {
    if (!clock.empty()) {
      config.clock = clock == "lockstep" ? phri::ArmSimServiceConfig::Clock::kLockstep : phri::ArmSimServiceConfig::Clock::kRealtime;
    }
    if (run_for >= 0.0) config.run_for = run_for;
    if (time_scale > 0.0) config.time_scale = time_scale;
  };
  return phri::service::serviceMain<phri::ArmSimServiceConfig>(
      argc, argv, phri::kName, "Bullet simulation of the arm behind the arm-driver LCM contract",
      "deploy/config/arm_sim.yaml", phri::loadArmSimConfig,
      [](phri::ArmSimServiceConfig& config, lcm::LCM& lcm) {
        const bool realtime = config.clock == phri::ArmSimServiceConfig::Clock::kRealtime;
        int64_t start_utime = realtime ? phri::service::wallUtime() : 0;
        phri::StateFile rest_file(config.state_file);
        const int dof = config.robot->dof();
        if (auto rest = rest_file.load<phri::ArmRest>([dof](const std::string& path) { return phri::readArmRest(path, dof); })) {
          config.arm.initial_q = rest->q;
          start_utime = phri::restartUtime(*rest, start_utime, std::llround(1e6 / config.arm.status_rate));
          spdlog::info("the arm resumes where it was ({}), its clock from {}", rest_file.path(), start_utime);
        } else if (rest_file.problem()) {
          spdlog::error("{}; starting at initial_q", *rest_file.problem());
        }
        return phri::ArmSimService(config, lcm, start_utime, rest_file).run();
      },
      add_options, adjust);
}
