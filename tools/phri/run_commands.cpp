// phri wait-arrival and phri run-report: when a run of the service graph has finished its task,
// and what it did (θ̂ path, interactions, regret against the person's θ*).
#include <lcm/lcm-cpp.hpp>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include <phri/arm_status_t.hpp>

#include <phri/bus/lcm_arm.hpp>
#include <phri/bus/run_log_reader.hpp>
#include <phri/config/planner_options_file.hpp>
#include <phri/config/sim_config.hpp>
#include <phri/evaluation/run_summary.hpp>
#include <phri/planning/planner.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/error.hpp>
#include "bus_support.hpp"
#include "commands.hpp"

namespace phri::cli {
namespace {

Eigen::VectorXd taskGoal(const Task& task) {
  if (!task.goal_joints) throw InputError(task.source, "arrival needs a joint goal (`goal:`)");
  return *task.goal_joints;
}

/// "table=1,cup=0.5" → {table: 1, cup: 0.5}.
std::map<std::string, double> parseWeights(const std::string& text, const std::string& option) {
  std::map<std::string, double> weights;
  for (const std::string& item : parseNameList(text)) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError(option, "expected name=weight, got '" + item + "'");
    const Eigen::VectorXd value = parseNumberList(item.substr(eq + 1), option);
    if (value.size() != 1) throw InputError(option, "expected one weight in '" + item + "'");
    weights[item.substr(0, eq)] = value[0];
  }
  if (weights.empty()) throw InputError(option, "no weights given");
  return weights;
}

std::string vectorText(const Eigen::VectorXd& v) {
  return fmt::format("[{:.4f}]", fmt::join(v.data(), v.data() + v.size(), ", "));
}

/// Feeds ARM_STATUS to an ArrivalDetector; counts samples that fail validation.
struct StatusWatcher {
  ArrivalDetector& arrival;
  int dof;
  int malformed = 0;
  void onStatus(const lcm::ReceiveBuffer*, const std::string& channel, const arm_status_t* msg) {
    try {
      arrival.observe(lcmio::fromLcm(*msg, dof, channel));
    } catch (const InputError&) {
      ++malformed;
    }
  }
};

}  // namespace

void addWaitArrivalCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("wait-arrival", "wait on LCM until the arm is at the task's goal and still");
  auto task_path = std::make_shared<std::string>();
  auto url = std::make_shared<std::string>();
  auto prefix = std::make_shared<std::string>();
  auto timeout = std::make_shared<double>(60.0);
  cmd->add_option("--task", *task_path, "task YAML (its goal)")->required();
  cmd->add_option("--lcm-url", *url, "LCM URL (default: LCM's)");
  cmd->add_option("--channel-prefix", *prefix, "prefix of the run's channels");
  cmd->add_option("--timeout", *timeout, "give up after this many wall-clock seconds")->check(CLI::PositiveNumber);
  cmd->footer("Prints {\"arrived\": …} on stdout. Exit code 0 on arrival, 1 on timeout or when LCM cannot be opened, 2 on "
              "bad input.");
  cmd->callback([=] {
    const Task task = loadTask(*task_path);
    ArrivalDetector arrival(taskGoal(task));
    lcm::LCM lcm(*url);
    exitUnlessOpen(lcm, *url);
    const int dof = task.robot->dof();
    const std::string channel = Channels{*prefix}("ARM_STATUS");
    StatusWatcher watcher{arrival, dof};
    lcm.subscribe(channel, &StatusWatcher::onStatus, &watcher);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(*timeout);
    while (!arrival.arrived() && std::chrono::steady_clock::now() < deadline) lcm.handleTimeout(100);
    nlohmann::json out = {{"arrived", arrival.arrived()}, {"malformed_status", watcher.malformed}};
    if (arrival.arrived()) out["utime"] = *arrival.arrivalUtime();
    std::cout << out.dump() << std::endl;
    if (!arrival.arrived()) std::exit(1);
  });
}

void addRunReportCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("run-report", "what a recorded run did: θ̂ path, interactions, regret against θ*");
  auto log_path = std::make_shared<std::string>();
  auto task_path = std::make_shared<std::string>();
  auto theta_text = std::make_shared<std::string>();
  auto prefix = std::make_shared<std::string>();
  auto text = std::make_shared<bool>(false);
  cmd->add_option("--log", *log_path, "LCM log of the run (lcm-logger)")->required();
  cmd->add_option("--task", *task_path, "task YAML the run used")->required();
  auto person_path = std::make_shared<std::string>();
  auto* star = cmd->add_option("--theta-star", *theta_text, "the person's true weights, name=w,... (e.g. table=1)");
  auto* person = cmd->add_option("--person", *person_path, "or: the phri-human-sim config of the run (its θ*)");
  star->excludes(person);
  auto person_sets = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--person-set", *person_sets, "KEY=VALUE over that config, as phri-human-sim's --set (e.g. preset=cup_relevant)")
      ->needs(person)
      ->allow_extra_args(false);
  cmd->add_option("--channel-prefix", *prefix, "prefix of the run's channels");
  cmd->add_flag("--text", *text, "a few human-readable lines instead of JSON");
  cmd->footer("ξ_θ* is the planner's plan from the task's start for efficiency 1 plus θ*. Exit code 2 on bad input.");
  cmd->callback([=] {
    const Task task = loadTask(*task_path);
    if (theta_text->empty() == person_path->empty()) throw InputError("run-report", "give one of --theta-star, --person");
    const auto theta_star =
        person_path->empty() ? parseWeights(*theta_text, "--theta-star") : loadHumanSimConfig(*person_path, *person_sets).human.theta_star;
    FeatureSet features = task.featureSet();
    const std::vector<std::string> names = features.names();
    const RunLog run = readRunLog(*log_path, task.robot->dof(), Channels{*prefix});
    const RunSummary summary =
        summariseRun(run, features, taskGoal(task), task.duration, task.waypoint_spacing, *log_path);

    Planner planner(task, loadPlannerOptions(*task_path));
    PlanRequest ideal = planner.defaultRequest();
    for (const auto& [name, weight] : theta_star) {
      const int i = features.find(name);
      if (i < 0) throw InputError("--theta-star", "feature '" + name + "' is not one of the task's");
      ideal.theta[i] += weight;
    }
    const PlanResult best = planner.plan(ideal);
    if (!best.usable) throw InputError(*task_path, "no usable plan for θ*: " + best.message);
    const Regret r = regret(theta_star, names, summary.phi_executed, best.features);

    nlohmann::json phi = nlohmann::json::object(), phi_ideal = nlohmann::json::object();
    for (size_t i = 0; i < names.size(); ++i) {
      phi[names[i]] = summary.phi_executed[static_cast<int>(i)];
      phi_ideal[names[i]] = best.features[static_cast<int>(i)];
    }
    nlohmann::json alarms = nlohmann::json::array();
    std::vector<std::string> alarm_text;
    for (const AlarmEpisode& a : summary.alarms) {
      alarms.push_back({{"raised_at_push", a.raised_at_push},
                        {"suggestion", a.suggestion},
                        {"cleared_at_push", a.cleared_at_push ? nlohmann::json(*a.cleared_at_push) : nlohmann::json()}});
      alarm_text.push_back(fmt::format("raised at push {} (suggested: {}), {}", a.raised_at_push, a.suggestion,
                                       a.cleared_at_push ? fmt::format("cleared at push {}", *a.cleared_at_push)
                                                         : std::string("not cleared")));
    }
    nlohmann::json path = nlohmann::json::array();
    for (const auto& theta : summary.theta_path) path.push_back(std::vector<double>(theta.data(), theta.data() + theta.size()));
    const nlohmann::json out = {{"log", *log_path},
                                {"interactions", summary.interactions},
                                {"learned_features", summary.learned_features},
                                {"theta_path", path},
                                {"theta_path_length", summary.theta_path_length},
                                {"arrived", summary.arrival_utime.has_value()},
                                {"duration", summary.duration},
                                {"phi_executed", phi},
                                {"phi_ideal", phi_ideal},
                                {"regret_feature", r.feature},
                                {"regret_feature_total", r.feature_total},
                                {"regret_cost", r.cost},
                                {"misspecification_alarms", alarms},
                                {"undecodable_messages", run.undecodable}};
    if (!*text) {
      std::cout << out.dump(2) << std::endl;
      return;
    }
    std::vector<std::string> steps, wishes;
    for (const auto& theta : summary.theta_path) steps.push_back(vectorText(theta));
    for (const auto& [name, weight] : theta_star) wishes.push_back(fmt::format("{} {:g}", name, weight));
    std::cout << fmt::format("θ̂ [{}]: {}\n", fmt::join(summary.learned_features, ", "), fmt::join(steps, " → "))
              << fmt::format("θ̂ path length {:.4f}; {} interactions; {} after {:.1f} s\n", summary.theta_path_length,
                             summary.interactions, summary.arrival_utime ? "arrived at the goal" : "NOT at the goal",
                             summary.duration)
              << fmt::format("regret against θ* ({}): feature {:.4f}, cost {:.4f}\n", fmt::join(wishes, ", "), r.feature_total,
                             r.cost)
              << (alarm_text.empty() ? std::string("no misspecification alarm\n")
                                     : fmt::format("misspecification alarm: {}\n", fmt::join(alarm_text, "; ")));
  });
}

}  // namespace phri::cli
