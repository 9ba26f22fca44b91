// phri-planner: ARM_STATUS + THETA → TRAJECTORY. Logic: phri::PlannerNode; this file wires
// config and LCM. Its HEARTBEAT, sent on during a plan, also feeds the arm driver's command
// watchdog.
#include <lcm/lcm-cpp.hpp>

#include <phri/bus/lcm_arm.hpp>
#include <phri/bus/lcm_inference.hpp>
#include <phri/bus/lcm_task.hpp>
#include <phri/config/planner_service_config.hpp>
#include <phri/planning/planner_node.hpp>
#include <phri/util/error.hpp>
#include "command_auth_support.hpp"
#include "service_support.hpp"

namespace phri {
namespace {

constexpr const char* kName = "phri-planner";

class PlannerService {
 public:
  PlannerService(const PlannerServiceConfig& config, lcm::LCM& lcm)
      : config_(config), lcm_(lcm), node_(config.task, config.node) {
    lcm.subscribe(channel("ARM_STATUS"), &PlannerService::onStatus, this)->setQueueCapacity(200);
    lcm.subscribe(channel("THETA"), &PlannerService::onTheta, this)->setQueueCapacity(100);
    lcm.subscribe(channel("TASK"), &PlannerService::onTask, this)->setQueueCapacity(10);
    // A budgeted replan's first good plan goes out at once; the converged one follows if better.
    node_.setEarlyPlanSink([this](const PlannerNode::Result& early) { handle(channel("THETA"), early); });
    // A plan that needs more seeds takes seconds (docs/services.md); meanwhile the HEARTBEAT
    // goes on, so an arm still tracking a plan does not hold for a planner that is working.
    node_.setProgress([this] { loop_.tick(); });
  }

  int run() {
    if (signer_) spdlog::info("signing TRAJECTORY and obeying only signed TASK with the key in {}", config_.auth_key_file);
    if (const auto& problem = node_.stateProblem()) {
      spdlog::error("plan {}; planning cold from the arm's state", *problem);
    }
    spdlog::info("planning {} ({} mode) once the arm reports its state", config_.task.source, modeName(config_.node.planner.mode));
    if (const auto& task = node_.activeTask()) spdlog::info("on task {} ({}) since TASK, from the state file", task->task_id, task->name);
    loop_.run(std::chrono::milliseconds(50));
    return 0;
  }

 private:
  std::string channel(const std::string& base) const { return config_.channels(base); }

  /// What `ch`'s message led to: a plan to publish, a note, or why it was dropped.
  void handle(const std::string& ch, const PlannerNode::Result& result) {
    if (result.dropped) loop_.drop(ch, *result.dropped);
    if (result.note) spdlog::info("{}", *result.note);
    if (result.save_error) spdlog::error("plan not saved: {}", *result.save_error);
    if (!result.plan) return;
    phri::trajectory_t msg = lcmio::toLcm(*result.plan, last_utime_);
    msg.theta_seq = node_.lastThetaSeq();
    msg.num_features = static_cast<int32_t>(config_.task.features.size());
    msg.feature_names.clear();
    for (const auto& f : config_.task.features) msg.feature_names.push_back(f->name());
    msg.theta.assign(node_.theta().data(), node_.theta().data() + node_.theta().size());
    service::publishCommand(lcm_, signer_.get(), channel("TRAJECTORY"), msg);
    if (!result.result) return;  // a plan sent again: its note said so
    const PlanResult& r = *result.result;
    if (r.status == PlanStatus::kBudgetReached) {
      spdlog::info("plan {} ({} waypoints, {:.1f} s) for θ̂ seq {}: the first checked plan cheaper than the last, "
                   "after {:.1f} ms; optimising on", result.plan->plan_id, r.trajectory.numWaypoints(),
                   r.trajectory.duration(), node_.lastThetaSeq(), r.time_ms);
      return;
    }
    spdlog::info("plan {} ({} waypoints, {:.1f} s) for θ̂ seq {}: {} in {:.0f} ms, {} Ipopt iterations, clearance {:.3f} m",
                 result.plan->plan_id, r.trajectory.numWaypoints(), r.trajectory.duration(), node_.lastThetaSeq(),
                 statusName(r.status), r.time_ms, r.ipopt_iterations, r.min_clearance);
    if (r.left_margin) spdlog::warn("plan {}: {}", result.plan->plan_id, *r.left_margin);
  }

  void onStatus(const lcm::ReceiveBuffer*, const std::string& ch, const phri::arm_status_t* msg) {
    try {
      last_utime_ = std::max(last_utime_, msg->utime);
      handle(ch, node_.onStatus(lcmio::fromLcm(*msg, config_.task.robot->dof(), ch)));
    } catch (const InputError& e) {
      loop_.drop(ch, e.what());
    }
  }

  void onTheta(const lcm::ReceiveBuffer*, const std::string& ch, const phri::theta_t* msg) {
    try {
      handle(ch, node_.onTheta(lcmio::fromLcm(*msg, ch)));
    } catch (const InputError& e) {
      loop_.drop(ch, e.what());
    }
  }

  void onTask(const lcm::ReceiveBuffer* buffer, const std::string& ch, const phri::task_t* msg) {
    if (auto refused = gate_.refusal(buffer, ch)) return loop_.reject(ch, *refused);
    try {
      handle(ch, node_.onTask(lcmio::fromLcm(*msg, config_.task.robot->dof(), ch)));
    } catch (const InputError& e) {
      loop_.reject(ch, e.what());
    }
  }

  const PlannerServiceConfig& config_;
  lcm::LCM& lcm_;
  PlannerNode node_;
  std::unique_ptr<CommandSigner> signer_ = service::makeSigner(config_.auth_key_file, "phri-planner");
  int64_t last_utime_ = 0;
  service::CommandGate gate_{lcm_, config_.auth_key_file, config_.auth_max_age, {config_.channels("TASK")},
                             [this] { return last_utime_; }};
  service::ServiceLoop loop_{lcm_, kName, config_.channels("HEARTBEAT"), [this] {
    std::string detail = node_.finished() ? "task finished" : "planning";
    if (const auto& task = node_.activeTask()) detail += "; " + taskAcknowledgement(task->task_id);
    return service::ServiceLoop::Status{service::utimeOrWall(last_utime_), node_.lastThetaSeq(), detail};
  }};
};

}  // namespace
}  // namespace phri

int main(int argc, char** argv) {
  return phri::service::serviceMain<phri::PlannerServiceConfig>(
      argc, argv, phri::kName, "plans and replans the task for the current θ̂",
      "deploy/config/planner.yaml", phri::loadPlannerServiceConfig,
      [](phri::PlannerServiceConfig& config, lcm::LCM& lcm) { return phri::PlannerService(config, lcm).run(); });
}
