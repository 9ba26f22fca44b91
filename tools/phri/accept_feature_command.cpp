// phri accept-feature: adds a feature to the running robot's hypothesis space (the
// misspecification alarm's suggestion, confirmed by an operator) and waits until THETA names it.
#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include <phri/feature_accept_t.hpp>
#include <phri/theta_t.hpp>

#include <phri/messages/channels.hpp>
#include "bus_support.hpp"
#include "commands.hpp"

namespace phri::cli {
namespace {

struct ThetaWatcher {
  std::string feature;
  std::optional<phri::theta_t> naming;  // the first THETA that names the feature
  void onTheta(const lcm::ReceiveBuffer*, const std::string&, const phri::theta_t* msg) {
    const auto& names = msg->feature_names;
    if (!naming && std::find(names.begin(), names.end(), feature) != names.end()) naming = *msg;
  }
};

}  // namespace

void addAcceptFeatureCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("accept-feature", "add a feature to the running robot's hypothesis space");
  auto name = std::make_shared<std::string>();
  auto url = std::make_shared<std::string>();
  auto prefix = std::make_shared<std::string>();
  auto timeout = std::make_shared<double>(3.0);
  cmd->add_option("name", *name, "the feature, e.g. table (the misspecification alarm's suggestion)")->required();
  cmd->add_option("--lcm-url", *url, "LCM URL (default: LCM's)");
  cmd->add_option("--channel-prefix", *prefix, "prefix of the run's channels");
  cmd->add_option("--timeout", *timeout, "wall-clock seconds to wait for THETA to name it")->check(CLI::PositiveNumber);
  cmd->footer("Publishes ACCEPT_FEATURE (three copies 10 ms apart: UDP may drop one, accepting is idempotent) and waits "
              "for a THETA that names the feature (the θ-learner adds it at θ̂ = 0; the β-estimator and planner follow "
              "THETA). Prints {\"confirmed\": …, \"features\": […]}. Exit 0 when confirmed, 1 when not (or LCM cannot be "
              "opened), 2 on bad input.");
  cmd->callback([=] {
    if (name->empty()) {
      std::cerr << "phri: accept-feature: the feature name is empty\n";
      std::exit(2);
    }
    lcm::LCM lcm(*url);
    exitUnlessOpen(lcm, *url);
    const Channels channels{*prefix};
    ThetaWatcher watcher;
    watcher.feature = *name;
    lcm.subscribe(channels("THETA"), &ThetaWatcher::onTheta, &watcher)->setQueueCapacity(100);
    phri::feature_accept_t msg;
    msg.name = *name;
    msg.source = "phri accept-feature";
    for (int copy = 0; copy < 3; ++copy) {
      msg.utime = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
      lcm.publish(channels("ACCEPT_FEATURE"), &msg);
      if (copy < 2) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(*timeout);
    while (!watcher.naming && std::chrono::steady_clock::now() < deadline) lcm.handleTimeout(20);
    nlohmann::json out = {{"feature", *name}, {"confirmed", watcher.naming.has_value()}};
    if (watcher.naming) out["features"] = watcher.naming->feature_names;
    std::cout << out.dump() << std::endl;
    if (!watcher.naming) std::exit(1);
  });
}

}  // namespace phri::cli
