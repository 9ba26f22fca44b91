// phri task: switches the running robot to another task (TASK), and waits until the planner
// sends a plan to its goal and every expected service says on its HEARTBEAT that it has the
// task, sending TASK again meanwhile (a service restarting when it was sent missed it).
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <functional>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include <phri/arm_status_t.hpp>
#include <phri/heartbeat_t.hpp>
#include <phri/trajectory_t.hpp>

#include <phri/bus/command_publish.hpp>
#include <phri/bus/lcm_task.hpp>
#include <phri/messages/channels.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/error.hpp>
#include "bus_support.hpp"
#include "commands.hpp"

namespace phri::cli {
namespace {

/// The bus's messages to the watcher's plain values.
struct WatcherWiring {
  TaskSwitchWatcher& watcher;
  void onStatus(const lcm::ReceiveBuffer*, const std::string&, const phri::arm_status_t* msg) {
    watcher.onStatus(msg->utime, msg->plan_id);
  }
  void onPlan(const lcm::ReceiveBuffer*, const std::string&, const phri::trajectory_t* msg) {
    if (msg->num_waypoints < 1 || msg->waypoints.empty()) return;
    const std::vector<double>& last = msg->waypoints.back();
    watcher.onPlan(msg->utime, msg->plan_id, Eigen::Map<const Eigen::VectorXd>(last.data(), static_cast<Eigen::Index>(last.size())));
  }
  void onHeartbeat(const lcm::ReceiveBuffer*, const std::string&, const phri::heartbeat_t* msg) {
    watcher.onHeartbeat(msg->name, msg->detail);
  }
};

void spin(lcm::LCM& lcm, double seconds, const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done() && std::chrono::steady_clock::now() < deadline) lcm.handleTimeout(20);
}

}  // namespace

void addTaskCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("task", "switch the running robot to another task (goal, timing, learned features)");
  auto file = std::make_shared<std::string>();
  auto known = std::make_shared<std::string>();
  auto initial = std::make_shared<std::string>();
  auto url = std::make_shared<std::string>();
  auto prefix = std::make_shared<std::string>();
  auto key = std::make_shared<std::string>();
  auto timeout = std::make_shared<double>(5.0);
  auto expect = std::make_shared<std::string>("phri-planner,phri-beta-estimator,phri-theta-learner");
  cmd->add_option("--task", *file, "task file: its goal (or goal_position), duration and waypoint_spacing")
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--known", *known, "features the robot learns in the task, e.g. table,cup (default: the configured ones)");
  cmd->add_option("--initial-theta", *initial, "their weights at the start, e.g. 0,0 (default: 0 each)");
  cmd->add_option("--lcm-url", *url, "LCM URL (default: LCM's)");
  cmd->add_option("--channel-prefix", *prefix, "prefix of the run's channels");
  cmd->add_option("--auth-key", *key, "sign TASK with this key (when the planner has auth_key_file)");
  cmd->add_option("--timeout", *timeout, "wall-clock seconds to wait for each answer")->check(CLI::PositiveNumber);
  cmd->add_option("--expect", *expect, "services that must acknowledge the task on their HEARTBEAT (comma-separated)")
      ->capture_default_str();
  cmd->footer("Waits for an ARM_STATUS (TASK carries the arm's time), publishes TASK (three copies 10 ms apart: UDP "
              "may drop one; a copy of the current task changes nothing), then waits for the planner's TRAJECTORY to the "
              "new goal and for each --expect service's HEARTBEAT to end with \"task <id>\", sending TASK again every "
              "second until then (same id, the arm's latest time). The θ-learner starts the task over at the first push on that plan. The robot, scene and feature "
              "definitions stay the services' own; only the goal, timing and learned features change (docs/services.md, "
              "\"Switching tasks\"). Prints {\"task_id\": …, \"confirmed\": …, \"plan_id\": …, "
              "\"missing\": […]}. Exit 0 when the plan and every acknowledgement came, 1 when not (or LCM cannot be opened or no arm is heard), 2 on bad input.");
  cmd->callback([=] {
    const Task source = loadTask(*file);
    TaskSwitch task;
    task.name = *file;
    task.goal_joints = source.goal_joints;
    if (!source.goal_joints) task.goal_position = source.goal_position;
    task.duration = source.duration;
    task.waypoint_spacing = source.waypoint_spacing;
    if (!known->empty()) task.known = parseNameList(*known);
    task.initial_theta = initial->empty() ? Eigen::VectorXd::Zero(static_cast<Eigen::Index>(task.known.size()))
                                          : parseNumberList(*initial, "--initial-theta");
    if (task.initial_theta.size() != static_cast<Eigen::Index>(task.known.size())) {
      throw InputError("--initial-theta", "needs one weight per --known feature");
    }
    const std::unique_ptr<CommandSigner> signer = signerFromKeyFile(*key, "phri task");
    lcm::LCM lcm(*url);
    exitUnlessOpen(lcm, *url);
    const Channels channels{*prefix};
    TaskSwitchWatcher watcher;
    WatcherWiring wiring{watcher};
    lcm.subscribe(channels("ARM_STATUS"), &WatcherWiring::onStatus, &wiring)->setQueueCapacity(1000);
    lcm.subscribe(channels("TRAJECTORY"), &WatcherWiring::onPlan, &wiring)->setQueueCapacity(100);
    lcm.subscribe(channels("HEARTBEAT"), &WatcherWiring::onHeartbeat, &wiring)->setQueueCapacity(100);
    const std::vector<std::string> expected = expect->empty() ? std::vector<std::string>{} : parseNameList(*expect);
    spin(lcm, *timeout, [&] { return watcher.armUtime().has_value(); });
    if (!watcher.armUtime()) {
      std::cerr << "phri: task: no ARM_STATUS on " << channels("ARM_STATUS") << " within " << *timeout << " s\n";
      std::exit(1);
    }
    task.utime = *watcher.armUtime();
    task.task_id = task.utime;  // arm time: increases from task to task, across tool runs
    if (auto problem = taskSwitchProblem(task, static_cast<int>(source.start.size()))) throw InputError(*file, *problem);
    watcher.sent(task);
    const auto done = [&] { return watcher.planId().has_value() && watcher.missing(expected).empty(); };
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(*timeout);
    for (int round = 0; !done() && std::chrono::steady_clock::now() < deadline; ++round) {
      // A copy of the current task changes nothing, so sending again is safe; it carries the
      // arm's latest time so that a signed copy is as fresh as the first.
      phri::task_t msg = lcmio::toLcm(task);
      msg.utime = std::max(task.utime, *watcher.armUtime());
      for (int copy = 0; copy < (round == 0 ? 3 : 1); ++copy) {
        publishCommand(lcm, signer.get(), channels("TASK"), msg);
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      spin(lcm, std::min(1.0, std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count()), done);
    }
    const bool confirmed = done();
    nlohmann::json out = {{"task_id", task.task_id}, {"utime", task.utime}, {"confirmed", confirmed}, {"missing", watcher.missing(expected)}};
    out["plan_id"] = watcher.planId() ? nlohmann::json(*watcher.planId()) : nlohmann::json();
    std::cout << out.dump() << std::endl;
    if (!confirmed) std::exit(1);
  });
}

}  // namespace phri::cli
