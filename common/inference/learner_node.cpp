#include <phri/inference/learner_node.hpp>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include <phri/formats/trajectory_file.hpp>
#include <phri/util/error.hpp>

namespace phri {

namespace {

std::vector<double> toVector(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

/// NaN ↔ null (JSON has no NaN).
nlohmann::json nullableArray(const Eigen::VectorXd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (double x : toVector(v)) out.push_back(std::isnan(x) ? nlohmann::json() : nlohmann::json(x));
  return out;
}

Eigen::VectorXd readProbabilities(const nlohmann::json& json, const char* key, size_t n, const std::string& path) {
  Eigen::VectorXd out = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(n), std::nan(""));
  if (!json.contains(key)) return out;
  const auto& values = json.at(key);
  if (!values.is_array() || values.size() != n) throw InputError(path, std::string(key) + " and features differ in length");
  for (size_t i = 0; i < n; ++i) {
    if (values[i].is_null()) continue;
    const double p = values[i].get<double>();
    if (!(p >= 0.0 && p <= 1.0)) throw InputError(path, std::string(key) + " holds a value outside [0, 1]");
    out[static_cast<Eigen::Index>(i)] = p;
  }
  return out;
}

nlohmann::json toJson(const MisspecificationEvidence& e) {
  return {{"pushes", e.pushes},
          {"pushes_below", e.pushes_below},
          {"pushes_in_doubt", e.pushes_in_doubt},
          {"evidence_pushes", e.evidence_pushes},
          {"known_sums", e.known_sums},
          {"candidate_sums", e.candidate_sums},
          {"candidate_theta", e.candidate_theta},
          {"known_theta_before", e.known_theta_before}};
}

/// Its shape only: MisspecificationMonitor::restore checks that it could have come from a monitor.
MisspecificationEvidence evidenceFromJson(const nlohmann::json& json) {
  MisspecificationEvidence e;
  e.pushes = json.at("pushes").get<int>();
  e.pushes_below = json.at("pushes_below").get<int>();
  // Files written before the alarm had its second clause: every push below alarm_below was in doubt too.
  e.pushes_in_doubt = json.value("pushes_in_doubt", e.pushes_below);
  e.evidence_pushes = json.at("evidence_pushes").get<int>();
  e.known_sums = json.at("known_sums").get<decltype(e.known_sums)>();
  e.candidate_sums = json.at("candidate_sums").get<decltype(e.candidate_sums)>();
  e.candidate_theta = json.at("candidate_theta").get<decltype(e.candidate_theta)>();
  // Files written before acceptance undid the known features' learning: nothing to undo.
  e.known_theta_before = json.value("known_theta_before", decltype(e.known_theta_before){});
  return e;
}

}  // namespace

std::string thetaStateText(const ThetaState& state) {
  const nlohmann::json json = {{"utime", state.utime},
                               {"seq", state.seq},
                               {"interaction_seq", state.interaction_seq},
                               {"features", state.features},
                               {"theta", std::vector<double>(state.theta.data(), state.theta.data() + state.theta.size())},
                               {"method", toString(state.method)},
                               {"p_relevant", nullableArray(state.p_relevant)},
                               {"p_sequential", nullableArray(state.p_sequential)},
                               {"relevance_log_odds", state.relevance_log_odds},
                               {"task_goal", toVector(state.task_goal)},
                               {"task_id", state.task_id},
                               {"task_utime", state.task_utime},
                               {"pending_task", state.pending_task ? toJson(*state.pending_task) : nlohmann::json()},
                               {"misspecification", toJson(state.misspecification)}};
  return json.dump(1) + "\n";
}

void saveThetaState(const ThetaState& state, const std::string& path) { writeFileAtomically(path, thetaStateText(state)); }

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
    state.p_relevant = readProbabilities(json, "p_relevant", theta.size(), path);
    state.p_sequential = readProbabilities(json, "p_sequential", theta.size(), path);
    if (json.contains("relevance_log_odds")) {
      state.relevance_log_odds = json.at("relevance_log_odds").get<std::map<std::string, double>>();
      for (const auto& [name, value] : state.relevance_log_odds) {
        if (!std::isfinite(value)) throw InputError(path, "relevance log-odds of '" + name + "' is not finite");
      }
    }
    if (json.contains("task_goal")) {
      const auto goal = json.at("task_goal").get<std::vector<double>>();
      state.task_goal = Eigen::Map<const Eigen::VectorXd>(goal.data(), static_cast<Eigen::Index>(goal.size()));
      if (!state.task_goal.allFinite()) throw InputError(path, "non-finite task_goal");
    }
    if (json.contains("task_id")) {
      state.task_id = json.at("task_id").get<int64_t>();
      state.task_utime = json.at("task_utime").get<int64_t>();
    }
    if (json.contains("pending_task") && !json.at("pending_task").is_null()) {
      const nlohmann::json& pending = json.at("pending_task");
      const int dof = pending.contains("goal_joints") ? static_cast<int>(pending.at("goal_joints").size()) : 0;
      state.pending_task = taskSwitchFromJson(pending, dof, path + ": pending_task");
    }
    if (json.contains("misspecification")) state.misspecification = evidenceFromJson(json.at("misspecification"));
    return state;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("malformed θ̂ state (") + e.what() + ")");
  }
}

ThetaLearnerNode::ThetaLearnerNode(ThetaLearner learner, std::string state_path, ChanceEfficiency chance)
    : learner_(std::move(learner)),
      configured_(learner_),
      monitor_(learner_.config().misspecification, std::move(chance), learner_.config().gains),
      file_(std::move(state_path)) {
  state_.features = learner_.featureNames();
  state_.theta = learner_.theta();
  state_.method = learner_.config().method;
  state_.relevance_mode = learner_.config().relevance.mode;
  state_.p_relevant = Eigen::VectorXd::Constant(state_.theta.size(), std::nan(""));
  syncRelevance();
  const std::optional<ThetaState> saved = file_.load<ThetaState>([&](const std::string& path) {
    ThetaState s = loadThetaState(path);
    if (s.task_id >= 0) {  // a switched task's features (onTask), whatever was configured
      ThetaLearner trial(s.features, s.theta, learner_.config());
      trial.filter().restore(s.relevance_log_odds, path);
      return s;
    }
    // The configured features first, then any accepted at run time (acceptFeature).
    const bool extends = s.features.size() >= state_.features.size() &&
                         std::equal(state_.features.begin(), state_.features.end(), s.features.begin());
    if (!extends) {
      throw InputError(path, fmt::format("holds θ̂ for features [{}], this learner's are [{}]", fmt::join(s.features, ", "),
                                         fmt::join(state_.features, ", ")));
    }
    ThetaLearner trial = learner_;  // accepted features and the filter's state must restore too, or the file is not used
    for (size_t i = state_.features.size(); i < s.features.size(); ++i) trial.addFeature(s.features[i], 0.0);
    trial.filter().restore(s.relevance_log_odds, path);
    return s;
  });
  if (saved) {
    if (saved->task_id >= 0) learner_ = ThetaLearner(saved->features, saved->theta, learner_.config());
    for (size_t i = learner_.featureNames().size(); i < saved->features.size(); ++i) learner_.addFeature(saved->features[i], 0.0);
    learner_.setTheta(saved->theta);
    learner_.filter().restore(saved->relevance_log_odds, file_.path());
    state_ = *saved;
    try {
      monitor_.restore(saved->misspecification, file_.path());
    } catch (const InputError& e) {
      // θ̂ is worth more than the monitor's evidence, which may be at odds with changed gains.
      evidence_problem_ = std::string(e.what()) + "; the monitor gathers the task's evidence afresh";
      state_.misspecification = monitor_.evidence();
    }
    state_.method = learner_.config().method;
    state_.relevance_mode = learner_.config().relevance.mode;
    syncRelevance();
    resumed_ = true;
  }
}

std::optional<std::string> ThetaLearnerNode::persist(const std::function<void()>& meanwhile) {
  state_.misspecification = monitor_.evidence();  // the monitor's, whatever changed it since
  // Without a file the text would be thrown away: in-process experiments run many pushes.
  return file_.save(file_.enabled() ? thetaStateText(state_) : std::string(), meanwhile);
}

void ThetaLearnerNode::syncRelevance() {
  state_.relevance_log_odds = learner_.filter().logOdds();
  state_.p_sequential.resize(static_cast<Eigen::Index>(state_.features.size()));
  for (size_t i = 0; i < state_.features.size(); ++i) {
    state_.p_sequential[static_cast<Eigen::Index>(i)] = learner_.filter().posterior(state_.features[i]);
  }
}

bool ThetaLearnerNode::adopt(const ThetaState& heard) {
  if (heard.features != state_.features || heard.seq <= state_.seq || heard.method != state_.method ||
      heard.relevance_mode != state_.relevance_mode) {
    return false;
  }
  learner_.setTheta(heard.theta);
  std::map<std::string, double> log_odds;
  for (size_t i = 0; i < heard.features.size(); ++i) {
    const double p = heard.p_sequential.size() == heard.theta.size() ? heard.p_sequential[static_cast<Eigen::Index>(i)] : 0.5;
    if (p > 0.0 && p < 1.0) log_odds[heard.features[i]] = logit(p);
  }
  learner_.filter().restore(log_odds, "THETA");
  const ThetaState mine = state_;
  state_ = heard;
  state_.task_goal = mine.task_goal;  // THETA carries none of these
  state_.task_id = mine.task_id;
  state_.task_utime = mine.task_utime;
  state_.pending_task = mine.pending_task;
  state_.relevance_mode = learner_.config().relevance.mode;
  if (state_.p_relevant.size() != state_.theta.size()) state_.p_relevant = Eigen::VectorXd::Constant(state_.theta.size(), std::nan(""));
  syncRelevance();
  persist();
  return true;
}

ThetaState ThetaLearnerNode::acceptFeature(const std::string& feature) {
  // Accepting the feature confirms that the task's pushes so far were about it: they are
  // learned as relevant ones (eq. 13 with P(r = 1) = 1 is eq. 14), from θ̂ = 0, and as
  // irrelevant ones (P(r = 1) = 0: no update) by the features the robot knew, whose θ̂ goes
  // back to where the task's first push found it. The relevance filter is told the same: the
  // next push starts from r = 1 for the accepted feature and r = 0 for those, not from the
  // prior (RelevanceFilter::confirm).
  learner_.addFeature(feature, monitor_.thetaIfAccepted(feature));  // throws, changing nothing, if it cannot join
  Eigen::VectorXd theta = learner_.theta();
  for (size_t i = 0; i < state_.features.size(); ++i) {
    const auto before = monitor_.knownThetaBeforeTask(state_.features[i]);
    if (!before) continue;
    theta[static_cast<Eigen::Index>(i)] = *before;
    learner_.filter().confirm(state_.features[i], false);
  }
  if (monitor_.evidence().pushes > 0) learner_.filter().confirm(feature, true);
  learner_.setTheta(theta);
  state_.features = learner_.featureNames();
  state_.theta = learner_.theta();
  state_.p_relevant.conservativeResize(state_.theta.size());
  state_.p_relevant[state_.theta.size() - 1] = std::nan("");
  ++state_.seq;
  syncRelevance();
  monitor_.reset();
  persist();
  return state_;
}

namespace {
/// Plans end on their goal to the optimiser's tolerance, far below this.
constexpr double kTaskGoalTolerance = 1e-3;  // rad
bool nearGoal(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && (a.size() == 0 || (a - b).cwiseAbs().maxCoeff() <= kTaskGoalTolerance);
}
}  // namespace

bool ThetaLearnerNode::onTask(const TaskSwitch& task) {
  if (task.task_id <= state_.task_id || (state_.pending_task && state_.pending_task->task_id == task.task_id)) return false;
  if (!task.known.empty()) ThetaLearner(task.known, task.initial_theta, learner_.config());  // throws without gains
  state_.pending_task = task;
  persist();
  return true;
}

bool ThetaLearnerNode::startsPendingTask(const BetaReport& report) const {
  const TaskSwitch& task = *state_.pending_task;
  if (report.utime <= task.utime) return false;
  const Eigen::VectorXd& goal = report.estimate.goal;
  if (task.goal_joints) return nearGoal(goal, *task.goal_joints);
  return goal.size() > 0 && (state_.task_goal.size() == 0 || !nearGoal(goal, state_.task_goal));
}

void ThetaLearnerNode::startTask(const TaskSwitch& task) {
  learner_ = task.known.empty() ? configured_ : ThetaLearner(task.known, task.initial_theta, learner_.config());
  state_.features = learner_.featureNames();
  state_.theta = learner_.theta();
  state_.p_relevant = Eigen::VectorXd::Constant(state_.theta.size(), std::nan(""));
  state_.interaction_seq = -1;
  state_.utime = task.utime;
  ++state_.seq;
  state_.task_id = task.task_id;
  state_.task_utime = task.utime;
  state_.task_goal = task.goal_joints.value_or(Eigen::VectorXd());
  state_.pending_task.reset();
  syncRelevance();
  monitor_.reset();
}

ThetaLearnerNode::Result ThetaLearnerNode::onEstimate(const BetaReport& report) {
  Result result;
  const std::string what = "estimate of interaction " + std::to_string(report.interaction_seq);
  if (state_.pending_task && startsPendingTask(report)) {
    startTask(*state_.pending_task);
    result.started_task = state_.task_id;
    result.save_error = persist();  // also when this push is dropped below
  }
  if (state_.task_id >= 0) {
    if (report.utime <= state_.task_utime) {
      result.dropped = what + ": from before task " + std::to_string(state_.task_id);
      return result;
    }
    // A push on a plan to another goal (the previous task's, tracked until the new plan arrives).
    const Eigen::VectorXd& goal = report.estimate.goal;
    if (goal.size() > 0 && state_.task_goal.size() > 0 && !nearGoal(goal, state_.task_goal)) {
      result.dropped = what + ": on a plan to another goal than task " + std::to_string(state_.task_id) + "'s";
      return result;
    }
  }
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
  // A push on a plan with another goal starts a new task: the relevance filter restarts.
  const Eigen::VectorXd& goal = report.estimate.goal;
  if (goal.size() > 0) {
    if (state_.task_goal.size() > 0 && !sameGoal(goal, state_.task_goal)) {
      learner_.startTask();
      monitor_.reset();
    }
    state_.task_goal = goal;
  }
  // θ̂ before the push: the monitor keeps it from the task's first counted push only (acceptFeature).
  const int counted = monitor_.verdict().pushes;
  std::map<std::string, double> theta_before;
  if (counted == 0) {
    for (size_t i = 0; i < state_.features.size(); ++i) theta_before[state_.features[i]] = learner_.theta()[static_cast<Eigen::Index>(i)];
  }
  result.update = learner_.update(report.estimate);
  state_.p_relevant = result.update.p_relevant;
  syncRelevance();
  std::map<std::string, double> posteriors;
  for (const std::string& name : state_.features) posteriors[name] = learner_.filter().posterior(name);
  const MisspecificationVerdict& verdict =
      monitor_.update(posteriors, report.estimate.u_h_norm2, report.estimate.features, report.estimate.candidates, theta_before);
  if (verdict.pushes > counted) result.verdict = verdict;
  state_.interaction_seq = report.interaction_seq;
  state_.utime = report.utime;
  if (result.update.changed()) {
    state_.theta = learner_.theta();
    ++state_.seq;
    result.changed = state_;
  }
  // Persist even without a change: a restart must not apply this interaction again.
  std::function<void()> send;
  if (result.changed && theta_sink_) send = [&] { theta_sink_(state_); };
  result.save_error = persist(send);
  return result;
}

}  // namespace phri
