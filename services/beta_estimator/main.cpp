// phri-beta-estimator: TRAJECTORY + INTERACTION → BETA_ESTIMATE. Logic: phri::BetaEstimatorNode;
// this file wires config and LCM.
#include <lcm/lcm-cpp.hpp>

#include <phri/bus/lcm_arm.hpp>
#include <phri/bus/lcm_inference.hpp>
#include <phri/bus/lcm_task.hpp>
#include <phri/config/inference_service_config.hpp>
#include <phri/inference/estimator_node.hpp>
#include <phri/util/error.hpp>
#include "service_support.hpp"

namespace phri {
namespace {

constexpr const char* kName = "phri-beta-estimator";

class BetaEstimatorService {
 public:
  BetaEstimatorService(const BetaEstimatorServiceConfig& config, lcm::LCM& lcm)
      : config_(config),
        lcm_(lcm),
        dof_(config.task.robot->dof()),
        task_features_(config.task.featureSet()),
        node_(BetaEstimator(task_features_.subset(config.known),
                            TrajectoryDeformation(config.task.deformation_window, config.task.deformation_mu),
                            config.inference.relevance, config.inference.estimator),
              config.remembered_plans) {
    // The learner's misspecification monitor needs the task's other features' u*
    // (docs/misspecification.md), and so does the relevance model's rival evidence (docs/relevance.md).
    node_.estimator().setCandidatesWhenNeeded(task_features_, config.inference.learner.misspecification.enabled);
    lcm.subscribe(config.channels("TRAJECTORY"), &BetaEstimatorService::onTrajectory, this)->setQueueCapacity(100);
    lcm.subscribe(config.channels("THETA"), &BetaEstimatorService::onTheta, this)->setQueueCapacity(100);
    lcm.subscribe(config.channels("INTERACTION"), &BetaEstimatorService::onInteraction, this)->setQueueCapacity(1000);
    lcm.subscribe(config.channels("TASK"), &BetaEstimatorService::onTask, this)->setQueueCapacity(10);
  }

  int run() {
    spdlog::info("estimating β̂ for [{}] ({} β̂, {} solver); u* of candidates [{}]", fmt::join(node_.estimator().featureNames(), ", "),
                 toString(config_.inference.estimator.variant), config_.inference.estimator.solver,
                 fmt::join(node_.estimator().candidateNames(), ", "));
    loop_.run(std::chrono::milliseconds(100));
    spdlog::info("stopping: {} estimates, {} messages dropped", estimates_, loop_.dropped());
    return 0;
  }

 private:
  void onTrajectory(const lcm::ReceiveBuffer*, const std::string& channel, const phri::trajectory_t* msg) {
    BetaEstimatorNode::PlanOutcome outcome;
    try {
      outcome = node_.onPlan(lcmio::fromLcm(*msg, dof_, channel));
    } catch (const InputError& e) {
      outcome.ignored = e.what();
    }
    if (outcome.ignored) loop_.drop(channel, *outcome.ignored);
    if (!outcome.held_events.empty()) {
      spdlog::info("plan {}: handling the {} interaction events held until it came", msg->plan_id,
                   outcome.held_events.size());
    }
    for (const BetaEstimatorNode::Result& result : outcome.held_events) handle(result, config_.channels("INTERACTION"));
    if (outcome.held_dropped) loop_.drop(config_.channels("INTERACTION"), *outcome.held_dropped);
  }

  void onInteraction(const lcm::ReceiveBuffer*, const std::string& channel, const phri::interaction_t* msg) {
    BetaEstimatorNode::Result result;
    try {
      result = node_.onInteraction(lcmio::fromLcm(*msg, dof_, channel));
    } catch (const InputError& e) {
      result.dropped = e.what();
    }
    handle(result, channel);
  }

  /// Publishes what an interaction event gave (or says why it gave nothing).
  void handle(const BetaEstimatorNode::Result& result, const std::string& channel) {
    if (result.recovered_dropped) loop_.drop(channel, *result.recovered_dropped);
    if (result.recovered) {
      spdlog::info("interaction {}: its end event was lost; estimated from its peak as the next push began",
                   result.recovered->interaction_seq);
      publish(*result.recovered);
    }
    if (result.dropped) return loop_.drop(channel, *result.dropped);
    if (result.report) publish(*result.report);
  }

  /// The learner's hypothesis space is the one to estimate for (it grows by an accepted feature).
  void onTheta(const lcm::ReceiveBuffer*, const std::string& channel, const phri::theta_t* msg) {
    try {
      const ThetaState theta = lcmio::fromLcm(*msg, channel);
      if (node_.followHypothesisSpace(theta.features, task_features_)) {
        spdlog::info("estimating β̂ for [{}] from now on (THETA seq {})", fmt::join(node_.estimator().featureNames(), ", "),
                     theta.seq);
      }
    } catch (const InputError& e) {
      loop_.drop(channel, e.what());
    }
  }

  /// A new task: the push in progress is abandoned; the task's features, if it names them.
  void onTask(const lcm::ReceiveBuffer*, const std::string& channel, const phri::task_t* msg) {
    try {
      if (node_.onTask(lcmio::fromLcm(*msg, dof_, channel), task_features_)) {
        spdlog::info("task {} ({}): estimating β̂ for [{}]", msg->task_id, msg->name,
                     fmt::join(node_.estimator().featureNames(), ", "));
      }
    } catch (const InputError& e) {
      loop_.drop(channel, e.what());
    }
  }

  void publish(const BetaReport& report) {
    last_utime_ = report.utime;
    const phri::beta_estimate_t out = lcmio::toLcm(report);
    lcm_.publish(config_.channels("BETA_ESTIMATE"), &out);
    ++estimates_;
    for (const FeatureEstimate& f : report.estimate.features) {
      spdlog::info("interaction {} plan {} t {:.2f} s: {} ΔΦ {:+.4f} β̂ {:.4f} P(relevant) {:.3f} ({})", report.interaction_seq,
                   report.plan_id, report.trajectory_time, f.name, f.delta_phi, f.beta, f.p_relevant, toString(f.status()));
    }
  }

  const BetaEstimatorServiceConfig& config_;
  lcm::LCM& lcm_;
  int dof_;
  FeatureSet task_features_;  // built once: THETA arrives every second
  BetaEstimatorNode node_;
  int64_t last_utime_ = 0, estimates_ = 0;
  service::ServiceLoop loop_{lcm_, kName, config_.channels("HEARTBEAT"), [this] {
    std::string detail = std::to_string(estimates_) + " estimates";
    if (node_.taskId() >= 0) detail += "; " + taskAcknowledgement(node_.taskId());
    return service::ServiceLoop::Status{service::utimeOrWall(last_utime_), node_.lastSeqHandled(), detail};
  }};
};

}  // namespace
}  // namespace phri

int main(int argc, char** argv) {
  return phri::service::serviceMain<phri::BetaEstimatorServiceConfig>(
      argc, argv, phri::kName, "relevance (β̂, P(r | β̂)) of each physical correction",
      "deploy/config/beta_estimator.yaml", phri::loadBetaEstimatorServiceConfig,
      [](phri::BetaEstimatorServiceConfig& config, lcm::LCM& lcm) { return phri::BetaEstimatorService(config, lcm).run(); });
}
