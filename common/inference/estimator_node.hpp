#pragma once
/// @file
/// The β-estimator service's logic, without LCM: remembers the recent plans by id and turns
/// each physical interaction on one of them into a β-estimate.
///
/// One push, one estimate: the monitor reports a push as start, ongoing samples and end; the
/// node keeps the sample with the largest ‖u_H‖ (the peak of the person's effort, the sample
/// most like the single (t_push, u_H) the authors recorded per correction) and estimates on the
/// end. Decisions use message utimes only, so replaying a log reproduces them.

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <phri/inference/beta_estimator.hpp>
#include <phri/messages/arm.hpp>
#include <phri/messages/beta_estimate.hpp>
#include <phri/messages/interaction.hpp>
#include <phri/messages/task_switch.hpp>

namespace phri {

class BetaEstimatorNode {
 public:
  /// Keeps the last `remembered_plans` plans (a push may refer to a plan just replaced).
  explicit BetaEstimatorNode(BetaEstimator estimator, int remembered_plans = 8);

  /// At most this many events are held before the first plan (a restarted estimator waits up to
  /// a second for the planner's copy of its plan; the monitor sends a push's samples at 100 Hz).
  static constexpr size_t kMaxHeldEvents = 500;

  struct Result {
    /// The estimate of an earlier push whose end event was lost on the way: estimated from its
    /// peak when this event shows a new push has begun. Published before `report`.
    std::optional<BetaReport> recovered;
    std::optional<BetaReport> report;
    std::optional<std::string> dropped;  ///< why the event was ignored; state untouched
    /// Why the recovered push could not be estimated (its plan forgotten, u* failed).
    std::optional<std::string> recovered_dropped;
    /// Kept, not handled: the node knows no plan yet (it has just started) and handles the event
    /// when the plan it names arrives (onPlan).
    bool held = false;
  };

  struct PlanOutcome {
    /// Why the plan was ignored (an id below the newest one seen, or a joint count unlike the
    /// estimator's). A copy of the newest plan (the planner sends its current plan again every
    /// second) changes nothing and is not an error.
    std::optional<std::string> ignored;
    /// The first plan: the events held for it, handled now in the order they came (a push under
    /// way when the estimator restarted is estimated, not lost).
    std::vector<Result> held_events;
    /// Why the other held events were let go (they name another plan).
    std::optional<std::string> held_dropped;
  };
  /// A new plan, and the events held for it.
  PlanOutcome onPlan(const TimedPlan& plan);

  /// One INTERACTION event, as bus/lcm_arm validates it (finite u_h, q and trajectory_time).
  /// Before the first plan, events are held (Result::held). Events that do not fit the node's
  /// state (unknown plan, stale, a joint count unlike the plan's, a utime off its time on the
  /// plan) are dropped with the reason. A copy of an event
  /// already handled (same utime: a duplicated message) is dropped, so a push is estimated once.
  Result onInteraction(const InteractionEvent& event);

  /// Follows the θ-learner's hypothesis space (the features THETA names, e.g. after an accepted
  /// feature): when `names` differ from the estimator's features, later pushes are estimated
  /// for them, picked from `task_features`, with the same deformation, relevance model, options
  /// and candidates. Returns whether it changed; throws InputError naming a feature the task
  /// does not have or cannot learn (the state is then unchanged).
  bool followHypothesisSpace(const std::vector<std::string>& names, const FeatureSet& task_features);

  /// TASK: the push in progress (on the previous task) and the held events are abandoned, events from before the
  /// task are dropped as stale, and when the task names its known features later pushes are
  /// estimated for them at once (else THETA's features are followed as always). Copies and
  /// older tasks change nothing. Throws InputError as followHypothesisSpace (state unchanged).
  /// Returns whether it switched.
  bool onTask(const TaskSwitch& task, const FeatureSet& task_features);

  /// Another hypothesis space (an accepted feature): later pushes are estimated with
  /// `estimator`; the remembered plans are kept.
  void replaceEstimator(BetaEstimator estimator) {
    estimator_.reset();
    estimator_.emplace(std::move(estimator));
  }
  const BetaEstimator& estimator() const { return *estimator_; }
  BetaEstimator& estimator() { return *estimator_; }
  int64_t lastSeqHandled() const { return last_seq_; }
  /// The TASK followed since onTask, -1 when none (the configured task).
  int64_t taskId() const { return task_id_; }

 private:
  const TimedPlan* findPlan(int64_t plan_id) const;
  /// The push whose peak is `peak` ends: its estimate, or why there is none.
  void estimatePeak(const InteractionEvent& peak, std::optional<BetaReport>& report, std::optional<std::string>& dropped);

  std::optional<BetaEstimator> estimator_;  // always set; optional only to be replaceable
  size_t remembered_plans_;
  std::deque<TimedPlan> plans_;  // oldest first
  int64_t newest_plan_id_ = -1;
  std::optional<InteractionEvent> peak_;  // the push in progress
  std::vector<InteractionEvent> held_;    // before the first plan, in arrival order
  int64_t last_utime_ = 0;
  int64_t last_seq_ = -1;
  int64_t task_id_ = -1;
};

}  // namespace phri
