// The services' state files, as read at start: the θ-learner's θ̂ file (loadThetaState, an
// InputError when unusable; ThetaLearnerNode, which also restores the relevance filter and the
// misspecification evidence from it) and the planner's last plan (PlannerNode). Both nodes set
// an unusable file aside and start without it: they must never throw for the file.
#include <phri/config/inference_service_config.hpp>
#include <phri/inference/learner_node.hpp>
#include <phri/planning/planner_node.hpp>
#include <phri/task/task_file.hpp>
#include "fuzz_support.hpp"

namespace {

const phri::Task& task() {
  static const phri::Task t = phri::loadTask(PHRI_SOURCE_DIR "/deploy/tasks/default.yaml");
  return t;
}

const phri::ThetaLearnerServiceConfig& learnerConfig() {
  static const phri::ThetaLearnerServiceConfig c =
      phri::loadThetaLearnerServiceConfig(PHRI_SOURCE_DIR "/deploy/config/theta_learner.yaml");
  return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = phri::fuzz::scratch().write("state.json", data, size);
  phri::fuzz::expectOnlyInputError([&] { (void)phri::loadThetaState(path); });
  {
    const phri::ThetaLearnerServiceConfig& c = learnerConfig();
    phri::ThetaLearnerNode learner(phri::ThetaLearner(c.known, c.initial_theta, c.inference.learner), path);
  }
  phri::fuzz::scratch().removeStartingWith("state.json.corrupt-");
  phri::fuzz::scratch().write("state.json", data, size);  // as it was, for the planner
  phri::PlannerNodeOptions options;
  options.theta = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(task().features.size()));
  options.state_file = path;
  phri::PlannerNode node(task(), options);  // an unusable file is moved aside, not thrown
  phri::fuzz::scratch().removeStartingWith("state.json.corrupt-");
  return 0;
}
