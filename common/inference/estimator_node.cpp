#include <phri/inference/estimator_node.hpp>

#include <algorithm>
#include <cmath>

#include <phri/util/error.hpp>

namespace phri {

BetaEstimatorNode::BetaEstimatorNode(BetaEstimator estimator, int remembered_plans)
    : estimator_(std::move(estimator)), remembered_plans_(std::max(1, remembered_plans)) {}

BetaEstimatorNode::PlanOutcome BetaEstimatorNode::onPlan(const TimedPlan& plan) {
  PlanOutcome outcome;
  if (plan.plan_id == newest_plan_id_) return outcome;  // a copy: the planner sends its plan again every second
  if (plan.plan_id < newest_plan_id_) {
    outcome.ignored = "plan " + std::to_string(plan.plan_id) + " is not newer than plan " + std::to_string(newest_plan_id_);
    return outcome;
  }
  try {
    plan.trajectory.validate("plan " + std::to_string(plan.plan_id));
  } catch (const InputError& e) {
    outcome.ignored = e.what();
    return outcome;
  }
  newest_plan_id_ = plan.plan_id;
  plans_.push_back(plan);
  while (plans_.size() > remembered_plans_) plans_.pop_front();
  const std::vector<InteractionEvent> held = std::move(held_);
  held_.clear();
  size_t elsewhere = 0;
  for (const InteractionEvent& event : held) {
    if (event.plan_id == plan.plan_id) outcome.held_events.push_back(onInteraction(event));
    else ++elsewhere;
  }
  if (elsewhere > 0) {
    outcome.held_dropped = "held before the first plan, " + std::to_string(elsewhere) +
                           " of the interaction events name another plan than " + std::to_string(plan.plan_id);
  }
  return outcome;
}

namespace {
constexpr double kMaxClockOffset = 0.1;  // s: a few status periods
}  // namespace

const TimedPlan* BetaEstimatorNode::findPlan(int64_t plan_id) const {
  for (const auto& plan : plans_) {
    if (plan.plan_id == plan_id) return &plan;
  }
  return nullptr;
}

BetaEstimatorNode::Result BetaEstimatorNode::onInteraction(const InteractionEvent& event) {
  Result result;
  const std::string what = "interaction " + std::to_string(event.seq);
  if (event.utime <= last_utime_) {
    result.dropped = what + ": utime " + std::to_string(event.utime) + " is not after the last one handled (" +
                     std::to_string(last_utime_) + ")";
    return result;
  }
  // A restarted monitor counts from 1 again, so a seq seen before is a new push when it starts.
  const bool in_progress = peak_ && peak_->seq == event.seq;
  if (event.seq == last_seq_ && event.phase != InteractionEvent::Phase::kStart && !in_progress) {
    result.dropped = what + ": already estimated";
    return result;
  }
  if (plans_.empty()) {
    if (held_.size() >= kMaxHeldEvents) {
      result.dropped = what + ": no plan yet, and " + std::to_string(held_.size()) + " events already held for one";
    } else {
      held_.push_back(event);
      result.held = true;
    }
    return result;
  }
  const TimedPlan* plan = findPlan(event.plan_id);
  if (!plan) {
    result.dropped = what + ": unknown plan_id " + std::to_string(event.plan_id);
    return result;
  }
  // The monitor stamps an event with the sample's utime and its time on the plan, so the two
  // must agree: that catches a stale or future utime on a channel too sporadic to order.
  const double offset = plan->timeAt(event.utime) - event.trajectory_time;
  if (std::abs(offset) > kMaxClockOffset) {
    result.dropped = what + ": utime " + std::to_string(event.utime) + " is " + std::to_string(offset) +
                     " s off its time on plan " + std::to_string(event.plan_id) + " (start + trajectory_time)";
    return result;
  }
  if (event.u_h.size() != plan->trajectory.dof()) {
    result.dropped = what + ": " + std::to_string(event.u_h.size()) + " torques for a " +
                     std::to_string(plan->trajectory.dof()) + "-joint plan";
    return result;
  }
  last_utime_ = event.utime;
  if (peak_ && (peak_->seq != event.seq || event.phase == InteractionEvent::Phase::kStart)) {
    // A new push began while one was open: the open push's end event was lost (or a restarted
    // monitor started over). It ended before this one began, so estimate it now.
    const InteractionEvent open = *peak_;
    peak_.reset();
    last_seq_ = open.seq;
    estimatePeak(open, result.recovered, result.recovered_dropped);
  }
  if (!peak_) peak_ = event;
  if (event.u_h.squaredNorm() > peak_->u_h.squaredNorm()) peak_ = event;
  if (event.phase != InteractionEvent::Phase::kEnd) return result;

  const InteractionEvent peak = *peak_;
  peak_.reset();
  last_seq_ = event.seq;
  estimatePeak(peak, result.report, result.dropped);
  return result;
}

void BetaEstimatorNode::estimatePeak(const InteractionEvent& peak, std::optional<BetaReport>& out,
                                     std::optional<std::string>& dropped) {
  const std::string what = "interaction " + std::to_string(peak.seq);
  const TimedPlan* peak_plan = findPlan(peak.plan_id);
  if (!peak_plan) {
    dropped = what + ": plan " + std::to_string(peak.plan_id) + " of the push's peak is no longer remembered";
    return;
  }
  BetaReport report;
  report.utime = peak.utime;
  report.interaction_seq = peak.seq;
  report.plan_id = peak.plan_id;
  report.trajectory_time = peak.trajectory_time;
  try {
    report.estimate = estimator_->estimate(peak_plan->trajectory, std::max(0.0, peak.trajectory_time), peak.u_h);
  } catch (const InputError& e) {
    dropped = what + ": " + e.what();
    return;
  }
  out = std::move(report);
}

bool BetaEstimatorNode::followHypothesisSpace(const std::vector<std::string>& names, const FeatureSet& task_features) {
  std::vector<std::string> wanted = names, have = estimator_->featureNames();
  std::sort(wanted.begin(), wanted.end());
  std::sort(have.begin(), have.end());
  if (wanted == have) return false;
  const std::vector<std::string> learnable = task_features.learnableNames();
  for (const std::string& name : names) {
    if (std::find(learnable.begin(), learnable.end(), name) == learnable.end()) {
      throw InputError("hypothesis space", "feature '" + name + "' is not a learnable feature of the task");
    }
  }
  BetaEstimator next(task_features.subset(names), estimator_->deformation(), estimator_->relevance(), estimator_->options());
  // The monitor's need is the one the service set up with: candidates before, candidates now.
  next.setCandidatesWhenNeeded(task_features, /*for_monitor=*/!estimator_->candidateNames().empty());
  replaceEstimator(std::move(next));
  return true;
}

bool BetaEstimatorNode::onTask(const TaskSwitch& task, const FeatureSet& task_features) {
  if (task.task_id <= task_id_) return false;
  if (!task.known.empty()) followHypothesisSpace(task.known, task_features);
  task_id_ = task.task_id;
  peak_.reset();
  held_.clear();
  last_utime_ = std::max(last_utime_, task.utime);
  return true;
}

}  // namespace phri
