// phri-theta-learner: BETA_ESTIMATE → THETA. Logic: phri::ThetaLearnerNode; this file wires
// config and LCM. θ̂ survives restarts in the state file (and, without one, from the bus).
#include <lcm/lcm-cpp.hpp>

#include <algorithm>

#include <phri/feature_accept_t.hpp>

#include <phri/bus/lcm_arm.hpp>
#include <phri/bus/lcm_inference.hpp>
#include <phri/bus/lcm_task.hpp>
#include <phri/config/inference_service_config.hpp>
#include <phri/inference/learner_node.hpp>
#include <phri/util/error.hpp>
#include "service_support.hpp"

namespace phri {
namespace {

constexpr const char* kName = "phri-theta-learner";

class ThetaLearnerService {
 public:
  ThetaLearnerService(const ThetaLearnerServiceConfig& config, lcm::LCM& lcm)
      : config_(config),
        lcm_(lcm),
        node_(ThetaLearner(config.known, config.initial_theta, config.inference.learner), config.state_file,
              config.inference.relevance.chance_efficiency) {
    // θ̂ out as soon as it is on file: the planner waits on it, the disk's fsync and the log do not.
    node_.setThetaSink([this](const ThetaState&) { publishTheta(); });
    lcm.subscribe(config.channels("BETA_ESTIMATE"), &ThetaLearnerService::onEstimate, this)->setQueueCapacity(100);
    lcm.subscribe(config.channels("THETA"), &ThetaLearnerService::onTheta, this)->setQueueCapacity(100);
    lcm.subscribe(config.channels("ACCEPT_FEATURE"), &ThetaLearnerService::onAccept, this)->setQueueCapacity(10);
    lcm.subscribe(config.channels("TASK"), &ThetaLearnerService::onTask, this)->setQueueCapacity(10);
  }

  int run() {
    service::Every republish(std::chrono::milliseconds(static_cast<int64_t>(1000 * config_.republish_period)));
    if (const auto& problem = node_.stateProblem()) {
      // One line: what was wrong, where the file went, what θ̂ the learner starts from.
      spdlog::error("θ̂ {}; starting from the configured initial θ̂ [{:.4f}] until a newer θ̂ is heard on {}",
                    *problem, fmt::join(node_.state().theta.data(), node_.state().theta.data() + node_.state().theta.size(), ", "),
                    config_.channels("THETA"));
    }
    spdlog::info("{} θ̂ [{}] = [{:.4f}] ({}), seq {}", node_.resumed() ? "resumed" : "initial", fmt::join(node_.state().features, ", "),
                 fmt::join(node_.state().theta.data(), node_.state().theta.data() + node_.state().theta.size(), ", "),
                 toString(node_.state().method), node_.state().seq);
    if (const auto& problem = node_.evidenceProblem()) spdlog::warn("{}", *problem);
    if (const MisspecificationVerdict& v = node_.monitor().verdict(); v.pushes > 0) {
      spdlog::info("resumed the misspecification monitor's evidence over {} push(es) of the task (alarm {}, suggested: {})",
                   v.pushes, v.alarm ? "raised" : "not raised", v.suggestion);
    }
    loop_.run(std::chrono::milliseconds(50), [&] {
      if (republish.due()) publishTheta();
    });
    return 0;
  }

 private:
  void publishTheta() {
    const phri::theta_t msg = lcmio::toLcm(node_.state());
    lcm_.publish(config_.channels("THETA"), &msg);
  }

  void onEstimate(const lcm::ReceiveBuffer*, const std::string& channel, const phri::beta_estimate_t* msg) {
    ThetaLearnerNode::Result result;
    try {
      result = node_.onEstimate(lcmio::fromLcm(*msg, channel));
    } catch (const InputError& e) {
      result.dropped = e.what();
    }
    if (result.started_task) {
      spdlog::info("task {} started by this push: θ̂ [{}] reset to its initial value, relevance to its prior",
                   *result.started_task, fmt::join(node_.state().features, ", "));
      alarmed_ = false;
      if (result.dropped) publishTheta();  // the reset θ̂, though this push is not learned from
    }
    if (result.dropped) return loop_.drop(channel, *result.dropped);
    const auto& u = result.update;
    spdlog::info("interaction {}: θ̂ [{:.4f}] → [{:.4f}]", node_.state().interaction_seq,
                 fmt::join(u.before.data(), u.before.data() + u.before.size(), ", "),
                 fmt::join(u.after.data(), u.after.data() + u.after.size(), ", "));
    reportSave(result.save_error);
    if (result.verdict) publishVerdict(*result.verdict, msg->utime, msg->interaction_seq);
  }

  void publishVerdict(const MisspecificationVerdict& verdict, int64_t utime, int64_t interaction_seq) {
    const phri::misspecification_t out = lcmio::toLcm(verdict, utime, interaction_seq);
    lcm_.publish(config_.channels("MISSPECIFICATION"), &out);
    if (verdict.alarm && !alarmed_) {
      const auto evidence = verdict.candidate_evidence.find(verdict.suggestion);
      const std::string why = evidence == verdict.candidate_evidence.end()
                                  ? std::string()
                                  : fmt::format(" ({:.2f} of the pushes, {:.1f} × its chance {:.2f})", evidence->second,
                                                evidence->second / verdict.chance.at(verdict.suggestion),
                                                verdict.chance.at(verdict.suggestion));
      if (verdict.suggestion == MisspecificationMonitor::kUnexplained) {
        spdlog::warn("misspecification: no known feature explains the last {} push(es), and no candidate does",
                     verdict.pushes_below);
      } else {
        spdlog::warn("misspecification: a candidate explains the last {} push(es) better than every known feature; "
                     "suggested feature: {}{}",
                     verdict.pushes_below, verdict.suggestion, why);
      }
    } else if (!verdict.alarm && alarmed_) {
      spdlog::info("misspecification alarm cleared at push {} of the task: a known feature explains the pushes again",
                   verdict.pushes);
    }
    alarmed_ = verdict.alarm;
  }

  bool alarmed_ = false;  // the last verdict's alarm: warn once when it is raised, say when it clears

  /// An operator's `phri accept-feature`: the feature joins θ̂, learned from the task's pushes
  /// so far, and the features known before forget them (once: the copies of the same request
  /// find it known and change nothing).
  void onAccept(const lcm::ReceiveBuffer*, const std::string& channel, const phri::feature_accept_t* msg) {
    const auto& known = node_.state().features;
    if (std::find(known.begin(), known.end(), msg->name) != known.end()) return;
    const int task_pushes = node_.monitor().verdict().pushes;
    try {
      node_.acceptFeature(msg->name);
    } catch (const InputError& e) {
      return loop_.drop(channel, e.what());
    }
    const std::string learned =
        task_pushes > 0 ? fmt::format(" (learned from the task's {} push(es), which the features known before no longer learn from)",
                                      task_pushes)
                        : std::string();
    spdlog::info("accepted feature {} from {}: θ̂ [{}] = [{:.4f}], seq {}{}", msg->name, msg->source,
                 fmt::join(node_.state().features, ", "),
                 fmt::join(node_.state().theta.data(), node_.state().theta.data() + node_.state().theta.size(), ", "),
                 node_.state().seq, learned);
    reportSave(node_.stateFile().writeError());
    publishTheta();
  }

  /// A new task: pending until the first push on a plan to its goal (ThetaLearnerNode::onTask).
  void onTask(const lcm::ReceiveBuffer*, const std::string& channel, const phri::task_t* msg) {
    try {
      // The learner knows no arm: any joint count; a goal the planner refuses never starts.
      if (!node_.onTask(lcmio::fromLcm(*msg, msg->num_joints, channel))) return;
    } catch (const InputError& e) {
      return loop_.drop(channel, e.what());
    }
    spdlog::info("task {} ({}): θ̂ starts over at the first push on a plan to its goal", msg->task_id, msg->name);
    reportSave(node_.stateFile().writeError());
  }

  void onTheta(const lcm::ReceiveBuffer*, const std::string& channel, const phri::theta_t* msg) {
    try {
      if (node_.adopt(lcmio::fromLcm(*msg, channel))) {
        spdlog::info("adopted θ̂ seq {} [{:.4f}] from the bus{}", node_.state().seq,
                     fmt::join(node_.state().theta.data(), node_.state().theta.data() + node_.state().theta.size(), ", "),
                     node_.stateProblem() ? " (instead of the unusable state file's)" : "");
        reportSave(node_.stateFile().writeError());
      }
    } catch (const InputError& e) {
      loop_.drop(channel, e.what());
    }
  }

  /// A failed state write is an error line each time; the first good write after one says so.
  void reportSave(const std::optional<std::string>& error) {
    if (error) {
      spdlog::error("θ̂ not saved: {}", *error);
    } else if (save_failing_) {
      spdlog::info("θ̂ saved to {} again", node_.stateFile().path());
    }
    save_failing_ = error.has_value();
  }

  const ThetaLearnerServiceConfig& config_;
  lcm::LCM& lcm_;
  bool save_failing_ = false;
  ThetaLearnerNode node_;
  service::ServiceLoop loop_{lcm_, kName, config_.channels("HEARTBEAT"), [this] {
    std::string detail = "θ̂ seq " + std::to_string(node_.state().seq);
    if (node_.heardTaskId() >= 0) detail += "; " + taskAcknowledgement(node_.heardTaskId());
    return service::ServiceLoop::Status{service::utimeOrWall(node_.state().utime), node_.state().interaction_seq, detail};
  }};
};

}  // namespace
}  // namespace phri

int main(int argc, char** argv) {
  return phri::service::serviceMain<phri::ThetaLearnerServiceConfig>(
      argc, argv, phri::kName, "learns θ̂ from β-estimates (fixed or adaptive update)",
      "deploy/config/theta_learner.yaml", phri::loadThetaLearnerServiceConfig,
      [](phri::ThetaLearnerServiceConfig& config, lcm::LCM& lcm) { return phri::ThetaLearnerService(config, lcm).run(); });
}
