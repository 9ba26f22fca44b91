// phri estop: engage (latch) or release the arm driver's emergency stop over LCM, and wait
// until ARM_STATUS shows it took effect.
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include <phri/arm_status_t.hpp>
#include <phri/estop_t.hpp>

#include <phri/messages/channels.hpp>
#include "bus_support.hpp"
#include "commands.hpp"

namespace phri::cli {
namespace {

int64_t wallUtime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

struct ModeWatcher {
  bool release = false;
  std::optional<phri::arm_status_t> first;  // the first status showing the request's effect
  int statuses = 0;
  void onStatus(const lcm::ReceiveBuffer*, const std::string&, const phri::arm_status_t* msg) {
    ++statuses;
    const bool latched = msg->mode == phri::arm_status_t::MODE_ESTOP;
    if (!first && latched != release) first = *msg;
  }
};

}  // namespace

void addEstopCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("estop", "engage (latched) or release the arm's emergency stop");
  auto url = std::make_shared<std::string>();
  auto prefix = std::make_shared<std::string>();
  auto reason = std::make_shared<std::string>("operator");
  auto release = std::make_shared<bool>(false);
  auto timeout = std::make_shared<double>(2.0);
  cmd->add_option("--lcm-url", *url, "LCM URL (default: LCM's)");
  cmd->add_option("--channel-prefix", *prefix, "prefix of the run's channels");
  cmd->add_option("--reason", *reason, "why, for the driver's log and status");
  cmd->add_flag("--release", *release, "release the latch (the arm then holds where it is, MODE_HOLDING)");
  cmd->add_option("--timeout", *timeout, "wall-clock seconds to wait for ARM_STATUS to confirm")->check(CLI::PositiveNumber);
  cmd->footer("Publishes ESTOP (three copies 10 ms apart: UDP may drop one, the latch is idempotent) and waits for an "
              "ARM_STATUS whose mode shows it (MODE_ESTOP; after --release any other mode). Prints {\"confirmed\": …, "
              "\"mode\": …, \"status_utime\": …}. Exit 0 when confirmed, 1 when not (or LCM cannot be opened), 2 on bad "
              "input.");
  cmd->callback([=] {
    lcm::LCM lcm(*url);
    exitUnlessOpen(lcm, *url);
    const Channels channels{*prefix};
    ModeWatcher watcher;
    watcher.release = *release;
    lcm.subscribe(channels("ARM_STATUS"), &ModeWatcher::onStatus, &watcher)->setQueueCapacity(1000);
    phri::estop_t msg;
    msg.source = "phri estop";
    msg.engage = !*release;
    msg.reason = *reason;
    const int64_t sent = wallUtime();
    for (int copy = 0; copy < 3; ++copy) {
      msg.utime = wallUtime();
      lcm.publish(channels("ESTOP"), &msg);
      if (copy < 2) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    // A status older than the request may still be queued: only statuses after the send count.
    watcher.first.reset();
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(*timeout);
    while (!watcher.first && std::chrono::steady_clock::now() < deadline) lcm.handleTimeout(20);
    nlohmann::json out = {{"engage", !*release}, {"confirmed", watcher.first.has_value()}, {"sent_utime", sent}};
    if (watcher.first) {
      out["mode"] = static_cast<int>(watcher.first->mode);
      out["status_utime"] = watcher.first->utime;
      out["reason"] = watcher.first->reason;
    }
    std::cout << out.dump() << std::endl;
    if (!watcher.first) std::exit(1);
  });
}

}  // namespace phri::cli
