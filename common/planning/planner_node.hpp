#pragma once
/// @file
/// The planner service's logic, without LCM: plans the task from the arm's measured state, and
/// replans from the current time and state, warm-started from the plan being tracked, whenever
/// the learned θ̂ changes.

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <phri/formats/state_file.hpp>
#include <phri/messages/arm.hpp>
#include <phri/messages/task_switch.hpp>
#include <phri/messages/theta.hpp>
#include <phri/planning/planner.hpp>
#include <phri/util/schema.hpp>
#include <phri/util/utime_gate.hpp>

namespace phri {

struct PlannerNodeOptions {
  PlannerOptions planner;  ///< the task file's `planner:` section
  /// One weight per task feature (task order); THETA messages overwrite the weights of the
  /// features they name.
  Eigen::VectorXd theta;
  /// s of arm time after the first status before the first plan, so the torque monitor can
  /// measure its sensor bias while the arm is still.
  double start_delay = 1.0;
  /// s of the tracked plan (to its next waypoint after that) a replan keeps and optimises from:
  /// the arm never has to jump to where a slow replan started, and the plan it receives starts
  /// exactly where it is being driven.
  double replan_lookahead = 1.0;
  /// When set, every published plan (with the θ̂ it was made for) is saved here atomically; a
  /// restarted node whose arm still tracks that plan adopts it instead of planning cold from a
  /// moving arm. In a config file, relative to that file.
  std::string state_file;

  /// The planner service's keys for these (planner and theta come from the task and its
  /// `initial_theta:`).
  template <class V>
  void visit(V& v) {
    v("start_delay", start_delay, schema::nonNegative());
    v("replan_lookahead", replan_lookahead, schema::nonNegative());
    v.path("state_file", state_file);
  }
};

class PlannerNode {
 public:
  /// The task's start is replaced by the arm's state. A state file it cannot use (truncated,
  /// empty, malformed, for another task or arm, unreadable) is moved aside (StateFile) and the
  /// node plans cold from the arm's state; stateProblem() says so. Never throws for the file.
  PlannerNode(const Task& task, PlannerNodeOptions options);

  /// The one line about a state file found unusable at start; nullopt when fine or absent.
  const std::optional<std::string>& stateProblem() const { return file_.problem(); }

  struct Result {
    std::optional<TimedPlan> plan;       ///< to publish
    std::optional<PlanResult> result;    ///< the planner's report when it planned (none for a plan sent again)
    std::optional<std::string> dropped;  ///< why the input was ignored
    std::optional<std::string> note;     ///< why it planned, when not for a θ̂ or the first status
    /// The plan could not be saved to the state file (e.g. a full disk): it is published all
    /// the same; the previous file is kept.
    std::optional<std::string> save_error;
  };

  /// ARM_STATUS. Plans the task on the first status (plan ids are the status utimes, so they
  /// keep increasing across planner restarts). When the arm reports HOLDING away from the goal
  /// (it refused a plan, or its watchdog fired), or IDLE and still away from it without the
  /// current plan after that plan ran out (a driver restarted late in it), plans the rest of
  /// the task from where it is, in the time the tracked plan had left from there (recoveryDuration), at most once
  /// a second — but not after it has seen an ESTOP. When the arm still tracks an older plan
  /// than the current one (or none) a second after it was sent (the TRAJECTORY was lost),
  /// sends the current plan again (`plan` without `result`, with a note), at most once a
  /// second; while the arm tracks the current plan, sends it again once a second without a
  /// note, for subscribers that started after it went out (a restarted β-estimator).
  Result onStatus(const ArmStatus& status);
  /// THETA. On a θ̂ newer than the last one used, replans from the latest status. After a
  /// TASK, a THETA older than the task (utime below the task's: the previous task's θ̂) is
  /// dropped.
  Result onTheta(const ThetaState& theta);
  /// TASK. A task newer than the current one (higher id) replaces the goal and timing, resets
  /// θ to the configured initial weights (those TASK names set to its initial weights), and
  /// plans cold from the arm's latest state to the new goal at once (or at the next status).
  /// Kept in the state file, so a restarted planner stays on the switched task. A copy of the
  /// current task changes nothing; a task for another arm or naming a feature the workcell
  /// does not have is dropped.
  Result onTask(const TaskSwitch& task);
  /// Where a budgeted replan's early plan goes (PlannerOptions::replan_budget_ms): called
  /// during onTheta with a Result like the one onTheta returns, to publish at once. Without a
  /// sink only the converged plan is published. The Result onTheta then returns holds a refined plan only
  /// when it costs less than the early one and arrives within half of the kept stretch of plan
  /// (replan_lookahead) in wall time; otherwise no plan.
  void setEarlyPlanSink(std::function<void(const Result&)> sink) { early_sink_ = std::move(sink); }
  /// Called while a plan is being made (Planner::setProgress), whichever input led to it.
  void setProgress(Planner::Progress progress);
  /// The task switched to last, if any.
  const std::optional<TaskSwitch>& activeTask() const { return active_; }
  /// The goal and timing being planned for: the configured task's, or the switched one's.
  const Task& task() const { return task_; }

  const Eigen::VectorXd& theta() const { return theta_; }
  int64_t lastThetaSeq() const { return theta_seq_; }
  const std::optional<TimedPlan>& current() const { return current_; }
  /// True once the tracked plan's time has run out: the task is done, no more replanning.
  bool finished() const;

 private:
  /// A cold plan (warm false) starts from status.q moved inside the position limits, where the
  /// arm stays for `dwell` s of arm time, and lasts `duration` s (≤ 0: the task's).
  Result planFrom(const ArmStatus& status, bool warm, double dwell = 0.0, double duration = 0.0);
  /// s the rest of the task takes from `q`, where the arm holds: the tracked plan's time left
  /// from its waypoint nearest `q`, at least what half the joints' velocity limits need to
  /// reach the goal, in whole waypoint spacings, at most the task's duration.
  double recoveryDuration(const Eigen::VectorXd& q) const;
  /// Makes `trajectory` (planned as `plan` reports) the current plan, id from the arm's clock.
  Result adopt(const ArmStatus& status, const Trajectory& trajectory, const PlanResult& plan);
  /// Saves the current plan and its θ̂ to the state file, if there is one; why not, if it failed.
  std::optional<std::string> save();
  bool atGoal(const Eigen::VectorXd& q) const;
  static constexpr int64_t kRecoveryPeriodUs = 1'000'000;
  /// µs of arm time between copies of the current plan (one the arm has not taken up, or one
  /// it tracks); longer than a replan takes, so a plan still on its way is not sent twice.
  static constexpr int64_t kRepublishPeriodUs = 1'000'000;

  /// The configured task with `active_`'s goal and timing; planner_ plans for it.
  void switchTo(const TaskSwitch& task);
  /// The configured initial weights with `task`'s known ones set; why not, when it names a
  /// feature the workcell does not have.
  std::optional<std::string> initialTheta(const TaskSwitch& task, Eigen::VectorXd& theta) const;

  const Task& configured_;
  Task task_;
  std::unique_ptr<Planner> planner_;
  std::optional<TaskSwitch> active_;
  Eigen::VectorXd theta_;
  int64_t theta_seq_ = -1;
  std::optional<ArmStatus> status_;
  UtimeGate clock_;  // ARM_STATUS order: stale and far-future samples are dropped
  std::optional<TimedPlan> current_;
  bool theta_pending_ = false;  // θ̂ changed before there was a state to plan from
  PlannerNodeOptions options_;
  StateFile file_;
  std::optional<TimedPlan> saved_;   // from the state file, until the arm confirms or denies it
  Eigen::VectorXd saved_theta_;
  int64_t saved_theta_seq_ = -1;
  int64_t first_utime_ = -1;
  bool estopped_ = false;
  int64_t last_recovery_utime_ = -1;
  int64_t last_publish_utime_ = -1;  // status utime of the last plan sent
  int64_t last_plan_id_ = -1;
  std::function<void(const Result&)> early_sink_;
  Planner::Progress progress_;
};

}  // namespace phri
