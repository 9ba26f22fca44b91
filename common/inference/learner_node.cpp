#include "inference/learner_node.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/trajectory_file.hpp"
#include "util/error.hpp"

namespace phri {

void saveThetaState(const ThetaState& state, const std::string& path) {
  const nlohmann::json json = {{"utime", state.utime},
                               {"seq", state.seq},
                               {"interaction_seq", state.interaction_seq},
                               {"features", state.features},
                               {"theta", std::vector<double>(state.theta.data(), state.theta.data() + state.theta.size())},
                               {"method", toString(state.method)}};
  writeFileAtomically(path, json.dump(1) + "\n");
}

ThetaState loadThetaState(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw InputError(path, "cannot open θ̂ state file");
  try {
    const nlohmann::json json = nlohmann::json::parse(file);
    ThetaState state;
    state.utime = json.at("utime").get<int64_t>();
    state.seq = json.at("seq").get<int64_t>();
    state.interaction_seq = json.at("interaction_seq").get<int64_t>();
    state.features = json.at("features").get<std::vector<std::string>>();
    const auto theta = json.at("theta").get<std::vector<double>>();
    if (theta.size() != state.features.size()) throw InputError(path, "theta and features differ in length");
    state.theta = Eigen::Map<const Eigen::VectorXd>(theta.data(), static_cast<Eigen::Index>(theta.size()));
    if (!state.theta.allFinite()) throw InputError(path, "non-finite θ̂");
    state.method = parseLearningMethod(json.at("method").get<std::string>(), path + ": method");
    return state;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("malformed θ̂ state (") + e.what() + ")");
  }
}

ThetaLearnerNode::ThetaLearnerNode(ThetaLearner learner, std::string state_path)
    : learner_(std::move(learner)), state_path_(std::move(state_path)) {
  state_.features = learner_.featureNames();
  state_.theta = learner_.theta();
  state_.method = learner_.config().method;
  if (!state_path_.empty() && std::filesystem::exists(state_path_)) {
    const ThetaState saved = loadThetaState(state_path_);
    if (saved.features != state_.features) {
      throw InputError(state_path_, "holds θ̂ for other features than this learner's");
    }
    learner_.setTheta(saved.theta);
    state_ = saved;
    state_.method = learner_.config().method;
    resumed_ = true;
  }
}

bool ThetaLearnerNode::adopt(const ThetaState& heard) {
  if (heard.features != state_.features || heard.seq <= state_.seq || heard.method != state_.method) return false;
  learner_.setTheta(heard.theta);
  state_ = heard;
  if (!state_path_.empty()) saveThetaState(state_, state_path_);
  return true;
}

ThetaLearnerNode::Result ThetaLearnerNode::onEstimate(const BetaReport& report) {
  Result result;
  const std::string what = "estimate of interaction " + std::to_string(report.interaction_seq);
  // Pushes are identified by time, not seq: a restarted monitor counts from 1 again.
  if (state_.interaction_seq >= 0 && report.utime <= state_.utime) {
    result.dropped = what + ": already applied or older than θ̂ (utime " + std::to_string(report.utime) +
                     " <= " + std::to_string(state_.utime) + ")";
    return result;
  }
  // The estimator reports every feature the robot knows; anything else is not ours to learn from.
  std::vector<std::string> named;
  for (const FeatureEstimate& f : report.estimate.features) named.push_back(f.name);
  std::vector<std::string> known = state_.features;
  std::sort(named.begin(), named.end());
  std::sort(known.begin(), known.end());
  if (named != known) {
    result.dropped = fmt::format("{}: names features [{}], the learner's are [{}]", what, fmt::join(named, ", "),
                                 fmt::join(known, ", "));
    return result;
  }
  result.update = learner_.update(report.estimate);
  state_.interaction_seq = report.interaction_seq;
  state_.utime = report.utime;
  if (result.update.changed()) {
    state_.theta = learner_.theta();
    ++state_.seq;
    result.changed = state_;
  }
  // Persist even without a change: a restart must not apply this interaction again.
  if (!state_path_.empty()) saveThetaState(state_, state_path_);
  return result;
}

}  // namespace phri
