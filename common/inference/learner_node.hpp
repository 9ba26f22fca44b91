#pragma once
/// @file
/// The θ-learner service's logic, without LCM: owns θ̂ and the relevance filter, applies each
/// β-estimate once, keeps both on disk so a restarted learner resumes where it stopped.
///
/// Task boundary of the relevance filter: a push on a plan whose goal (last waypoint) differs
/// from the goal of the previous push's plan (sameGoal, trajectory.hpp: more than 1e-6 rad in any joint)
/// starts a new task, and the filter restarts from its prior. The planner replans to the same
/// goal whenever θ̂ changes, so replans stay within the task; a new task file or TASK does not.
/// The goal travels with every β-estimate, so the rule is the same in the service graph and in
/// the in-process loop, and survives restarts of any service (the goal is persisted with θ̂).
///
/// TASK (onTask) is the explicit boundary. The learner knows no arm, so it cannot tell a TASK
/// the planner will follow from one it refuses (a goal for another arm, unreachable, unsigned):
/// it starts the task at the first push on a plan to the task's goal (for a position goal: the
/// first push after the task on a plan to another goal than the previous task's), when the
/// planner has shown it follows it. Starting: θ̂ back to its initial value (the task's own
/// known features and weights, or the configured ones), the relevance filter and the
/// misspecification monitor to their priors; from then on estimates from before the task or on
/// a plan to another goal are not learned from.

#include <functional>
#include <map>
#include <optional>
#include <string>

#include <phri/formats/state_file.hpp>
#include <phri/inference/misspecification_monitor.hpp>
#include <phri/inference/theta_learner.hpp>
#include <phri/messages/beta_estimate.hpp>
#include <phri/messages/task_switch.hpp>
#include <phri/messages/theta.hpp>

namespace phri {

/// θ̂ on disk: a small JSON file, written atomically (temporary file, then rename).
void saveThetaState(const ThetaState& state, const std::string& path);
/// The text saveThetaState writes.
std::string thetaStateText(const ThetaState& state);
/// Reads a θ̂ file; throws InputError naming it when it is unreadable or malformed. Files
/// without the relevance filter's keys (older ones) load with the filter at its prior.
ThetaState loadThetaState(const std::string& path);

class ThetaLearnerNode {
 public:
  /// Starts from `initial` unless `state_path` (may be empty) holds a θ̂ for the same features
  /// (or for them and features accepted later, acceptFeature), which it resumes. A state file
  /// it cannot use (truncated, empty, malformed, for other features, unreadable) is moved aside
  /// (StateFile) and the learner starts from `initial`; stateProblem() says so, and a newer θ̂
  /// heard on THETA is then adopted (adopt). Never throws for the file: a bad file must not
  /// stop the learner at every start. `chance`: the relevance model's chance efficiencies, for
  /// the misspecification monitor's suggestion.
  ThetaLearnerNode(ThetaLearner learner, std::string state_path, ChanceEfficiency chance = {});

  struct Result {
    /// θ̂ after a change: on file before it is returned, and before the θ̂ sink gets it.
    std::optional<ThetaState> changed;
    std::optional<std::string> dropped;  ///< why the estimate was ignored; state untouched
    ThetaUpdate update;                  ///< per-feature detail when applied
    /// The misspecification monitor after this push (applied pushes with a converged feature).
    std::optional<MisspecificationVerdict> verdict;
    /// The state file could not be written (e.g. a full disk): θ̂ changed in memory, the
    /// previous file is kept.
    std::optional<std::string> save_error;
    /// The pending TASK this push started (θ̂ was reset before the push was applied).
    std::optional<int64_t> started_task;
  };
  /// One β-estimate: applied once, in utime order (a push is known by its utime: a restarted
  /// monitor counts seqs from 1 again); dropped unless it names exactly the learner's features.
  Result onEstimate(const BetaReport& report);
  /// Where a changed θ̂ goes during onEstimate, once the state file holds it (a killed learner
  /// never sends a θ̂ its restart would not know) and before the file's fsync (which guards
  /// against a power cut, not against a kill): THETA goes out without waiting for the disk.
  void setThetaSink(std::function<void(const ThetaState&)> sink) { theta_sink_ = std::move(sink); }

  /// A THETA heard on the bus (e.g. from this learner before a restart that lost its file):
  /// adopted when it is for the same features and newer (higher seq) than ours, with the
  /// filter's state rebuilt from its posteriors. Returns whether it was (persisting it may have
  /// failed: stateFile().writeError()).
  bool adopt(const ThetaState& heard);

  /// The one line about a state file found unusable at start (and where it was moved); nullopt
  /// when the file was fine or absent.
  const std::optional<std::string>& stateProblem() const { return file_.problem(); }
  const StateFile& stateFile() const { return file_; }
  /// The one line about misspecification evidence in a resumed state file that the monitor
  /// could not take (MisspecificationMonitor::restore): θ̂ is resumed, the evidence is not.
  const std::optional<std::string>& evidenceProblem() const { return evidence_problem_; }

  /// Adds `feature` to the hypothesis space (an accepted suggestion). Its θ̂ is learned from 0
  /// over the task's pushes the monitor has counted, as relevant pushes (eq. 14 on their ΔΦ of
  /// the feature): acceptance is the confirmation that they were about it. So they were not
  /// about the features the robot knew: their θ̂ goes back to its value before the task's first
  /// counted push (what eq. 13 gives those pushes with P(r = 1) = 0). Persisted, so a
  /// restarted learner keeps it; the monitor starts over for the new space. Returns the new
  /// state. Throws InputError if it is known already or has no learning gains.
  ThetaState acceptFeature(const std::string& feature);

  /// TASK: a task newer than the current one (higher id) becomes the pending task, persisted,
  /// and starts with the first push on a plan to its goal (see the file comment; a later TASK
  /// replaces it). Returns whether it is new; a copy returns false. Throws InputError, state
  /// untouched, for a task naming a feature without learning gains.
  bool onTask(const TaskSwitch& task);

  const MisspecificationMonitor& monitor() const { return monitor_; }
  const ThetaState& state() const { return state_; }
  /// The newest TASK heard (pending or started), -1 when none (the configured task).
  int64_t heardTaskId() const { return state_.pending_task ? state_.pending_task->task_id : state_.task_id; }
  const ThetaLearner& learner() const { return learner_; }
  bool resumed() const { return resumed_; }

 private:
  void syncRelevance();  // state_'s filter fields from learner_'s filter
  /// state_, with the monitor's evidence as it is now, to the state file (StateFile::save;
  /// `meanwhile` between its rename and fsync).
  std::optional<std::string> persist(const std::function<void()>& meanwhile = {});
  /// Whether the push `report` starts the pending task (is on a plan to its goal).
  bool startsPendingTask(const BetaReport& report) const;
  void startTask(const TaskSwitch& task);  // θ̂ and relevance reset for `task`

  ThetaLearner learner_;
  const ThetaLearner configured_;  // the learner as configured: what a TASK without features resets to
  MisspecificationMonitor monitor_;
  StateFile file_;
  ThetaState state_;
  bool resumed_ = false;
  std::optional<std::string> evidence_problem_;
  std::function<void(const ThetaState&)> theta_sink_;
};

}  // namespace phri
