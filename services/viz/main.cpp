// phri-viz: the running system in a web page. Subscribes to ARM_STATUS, TRAJECTORY, INTERACTION,
// BETA_ESTIMATE, THETA, MISSPECIFICATION and HEARTBEAT and serves the page (viz/web) and a
// WebSocket of JSON frames.
// Logic: phri::viz::ViewState and WebServer; this file wires config and LCM. The LCM loop only
// queues frames for the server's thread, so no page can hold it up.
#include <lcm/lcm-cpp.hpp>

#include <filesystem>
#include <functional>
#include <memory>
#include <type_traits>

#include <phri/bus/lcm_arm.hpp>
#include <phri/bus/lcm_inference.hpp>
#include <phri/config/viz_config.hpp>
#include <phri/util/error.hpp>
#include <phri/viz/rate_gate.hpp>
#include <phri/viz/view_state.hpp>
#include <phri/viz/web_server.hpp>
#include "service_support.hpp"

namespace phri {
namespace {

constexpr const char* kName = "phri-viz";

std::string webRoot(const VizServiceConfig& config) {
  if (!config.web_root.empty()) return config.web_root;
  if (std::filesystem::is_regular_file(PHRI_VIZ_WEB_BUILD_DIR "/index.html")) return PHRI_VIZ_WEB_BUILD_DIR;
  return PHRI_VIZ_WEB_INSTALL_DIR;
}

class VizService {
 public:
  VizService(const VizServiceConfig& config, lcm::LCM& lcm, bool on_idle_cpu)
      : config_(config), lcm_(lcm), on_idle_cpu_(on_idle_cpu), dof_(config.task.robot->dof()), state_(config.task, "/robot.urdf", config.view),
        gate_(config.arm_status_hz), server_(config.server, webRoot(config), {{"/robot.urdf", config.robot_urdf}}) {
    if (!std::filesystem::is_regular_file(webRoot(config) + "/index.html")) {
      throw InputError(webRoot(config), "no index.html: build the page (cmake --build build --target phri-viz-web) or set web_root");
    }
    subscribe<phri::arm_status_t>("ARM_STATUS", [this](const auto& m, const std::string& c) { return state_.onArmStatus(lcmio::fromLcm(m, dof_, c)); });
    subscribe<phri::trajectory_t>("TRAJECTORY", [this](const auto& m, const std::string& c) { return state_.onPlan(lcmio::fromLcm(m, dof_, c)); });
    subscribe<phri::interaction_t>("INTERACTION", [this](const auto& m, const std::string& c) { return state_.onInteraction(lcmio::fromLcm(m, dof_, c)); });
    subscribe<phri::beta_estimate_t>("BETA_ESTIMATE", [this](const auto& m, const std::string& c) { return state_.onBeta(lcmio::fromLcm(m, c)); });
    subscribe<phri::theta_t>("THETA", [this](const auto& m, const std::string& c) { return state_.onTheta(lcmio::fromLcm(m, c)); });
    subscribe<phri::misspecification_t>("MISSPECIFICATION", [this](const auto& m, const std::string& c) { return state_.onMisspecification(lcmio::fromLcm(m, c)); });
    subscribe<phri::heartbeat_t>("HEARTBEAT", [this](const auto& m, const std::string& c) { return state_.onHeartbeat(lcmio::fromLcm(m, c)); });
  }

  int run() {
    spdlog::info("page at http://{}:{}/ ({} from {}), task {}, cpu priority {}", config_.server.bind_address, server_.port(),
                 "page", webRoot(config_), config_.task.source, on_idle_cpu_ ? "idle (SCHED_IDLE)" : "normal");
    loop_.run(std::chrono::milliseconds(5), [this] { pump(); });
    const auto stats = server_.stats();
    spdlog::info("stopping: {} messages shown, {} dropped, {} page frames dropped", handled_, loop_.dropped(), stats.dropped);
    return 0;
  }

 private:
  template <class Message, class Handle>
  void subscribe(const std::string& base, Handle handle) {
    auto callback = [this, handle](const lcm::ReceiveBuffer*, const std::string& channel, const Message* msg) {
      viz::ViewState::Frames frames;
      try {
        frames = handle(*msg, channel);
      } catch (const InputError& e) {
        return loop_.drop(channel, e.what());
      }
      ++handled_;
      if constexpr (std::is_same_v<Message, phri::arm_status_t>) last_utime_ = msg->utime;  // the heartbeat's time
      for (const auto& frame : frames) server_.broadcast(frame.dump());
      pump();
    };
    auto handler = std::make_shared<Handler<Message>>(Handler<Message>{callback});
    lcm_.subscribe(config_.channels(base), &Handler<Message>::on, handler.get())->setQueueCapacity(1000);
    handlers_.push_back(handler);
  }

  // This LCM's subscribe takes a member function, not a lambda.
  template <class Message>
  struct Handler {
    std::function<void(const lcm::ReceiveBuffer*, const std::string&, const Message*)> call;
    void on(const lcm::ReceiveBuffer* buffer, const std::string& channel, const Message* msg) { call(buffer, channel, msg); }
  };

  // New or lagging pages get a snapshot; the arm goes out when the gate opens (≤ arm_status_hz).
  void pump() {
    for (const int64_t page : server_.takeJoined()) server_.send(page, state_.snapshot().dump());
    if (state_.armPending() && gate_.open(viz::RateGate::Clock::now())) server_.broadcast(state_.takeArmFrame().dump());
  }

  const VizServiceConfig& config_;
  lcm::LCM& lcm_;
  bool on_idle_cpu_;
  int dof_;
  viz::ViewState state_;
  viz::RateGate gate_;
  viz::WebServer server_;
  int64_t handled_ = 0, last_utime_ = 0;
  std::vector<std::shared_ptr<void>> handlers_;
  service::ServiceLoop loop_{lcm_, kName, config_.channels("HEARTBEAT"), [this] {
    const auto stats = server_.stats();
    return service::ServiceLoop::Status{service::utimeOrWall(last_utime_), -1,
                                        fmt::format("{} page(s), port {}", stats.pages, server_.port())};
  }};
};

}  // namespace
}  // namespace phri

int main(int argc, char** argv) {
  return phri::service::serviceMain<phri::VizServiceConfig>(
      argc, argv, phri::kName, "serves a 3-D web view of the running system (docs/viz.md)", "deploy/config/viz.yaml",
      phri::loadVizConfig, [](phri::VizServiceConfig& config, lcm::LCM& lcm) {
        // Before the server's threads start, so that they inherit it.
        const bool idle = config.cpu_priority == "idle" && phri::service::runOnIdleCpu();
        return phri::VizService(config, lcm, idle).run();
      });
}
