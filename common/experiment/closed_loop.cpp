#include <phri/experiment/closed_loop.hpp>

#include <chrono>
#include <cmath>

#include <phri/util/error.hpp>

namespace phri {
namespace {

double seconds(int64_t us) { return 1e-6 * static_cast<double>(us); }

}  // namespace

Eigen::VectorXd initialTheta(const ExperimentSetup& setup, const std::vector<std::string>& known) {
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(known.size()));
  for (size_t i = 0; i < known.size(); ++i) {
    const auto it = setup.learner_initial_theta.find(known[i]);
    if (it != setup.learner_initial_theta.end()) theta[static_cast<Eigen::Index>(i)] = it->second;
  }
  return theta;
}

ClosedLoop::ClosedLoop(const ExperimentSetup& setup, ClosedLoopConfig config)
    : setup_(setup), config_(std::move(config)) {
  if (config_.estimators.empty()) throw InputError("closed loop", "needs at least one hypothesis space");
  const Task& task = setup_.task;
  SimulatedArmConfig arm = setup_.arm;
  arm.seed = config_.sensor_seed;
  // In process the first plan is made for this very arm at its first sample: no commander of
  // an earlier run can be left over, so the services' start guard does not apply.
  arm.control.start_guard = 0.0;
  arm_ = std::make_unique<SimulatedArm>(*task.robot, arm, 0);
  monitor_ = std::make_unique<TorqueMonitor>(task.robot->dof(), setup_.monitor);
  human_ = std::make_unique<SimulatedHuman>(task.featureSet(), config_.human);
  // As services/beta_estimator/main.cpp: the estimator's μ follows the simulator's torque sign.
  const TrajectoryDeformation deformation(task.deformation_window, setup_.deformation_mu);
  for (const auto& known : config_.estimators) {
    estimators_.emplace_back(BetaEstimator(task.featureSet().subset(known), deformation, setup_.inference.relevance,
                                           setup_.inference.estimator),
                             setup_.remembered_plans);
  }
  // As services/beta_estimator/main.cpp: candidates for the monitor and for the rival evidence.
  estimators_.front().estimator().setCandidatesWhenNeeded(task.featureSet(), config_.suggest);
  LearnerConfig learner = setup_.inference.learner;
  learner.method = config_.method;
  if (config_.relevance_mode) learner.relevance.mode = *config_.relevance_mode;
  const std::vector<std::string>& known = estimators_.front().estimator().featureNames();
  learner_ = std::make_unique<ThetaLearnerNode>(ThetaLearner(known, initialTheta(setup_, known), learner), "",
                                                setup_.inference.relevance.chance_efficiency);
  // The planner starts from planner.yaml's weights with the learner's initial θ̂ on top (the
  // learner republishes it within a second of starting, before the planner's start delay).
  PlannerNodeOptions planner = setup_.planner;
  for (size_t i = 0; i < known.size(); ++i) planner.theta[setup_.featureIndex(known[i], "closed loop")] = learner_->state().theta[i];
  planner_ = std::make_unique<PlannerNode>(task, planner);
}

ClosedLoop::~ClosedLoop() = default;

void ClosedLoop::accept(const std::string& feature, LoopRecord& record) {
  const ThetaState state = learner_->acceptFeature(feature);
  estimators_.front().followHypothesisSpace(state.features, setup_.task.featureSet());
  record.accepted_features.push_back(feature);
  record.thetas.push_back(state);
  handle(planner_->onTheta(state), record);
}

void ClosedLoop::deliver(const TimedPlan& plan, LoopRecord& record) {
  if (!record.first_plan) record.first_plan = plan;
  if (arm_->offerPlan(plan)) ++record.plan_refusals;
  human_->setPlan(plan);
  for (auto& estimator : estimators_) estimator.onPlan(plan);
}

void ClosedLoop::handle(const PlannerNode::Result& result, LoopRecord& record) {
  if (result.result) record.planning_time += 1e-3 * result.result->time_ms;
  if (result.result && !result.plan) ++record.replan_failures;
  if (!result.plan) return;
  if (result.result) ++record.plans;  // a plan sent again (no result: a copy) is not another plan
  deliver(*result.plan, record);
}

LoopRecord ClosedLoop::run() {
  const auto wall_start = std::chrono::steady_clock::now();
  const Task& task = setup_.task;
  LoopRecord record;
  record.thetas.push_back(learner_->state());
  const int n_waypoints = static_cast<int>(std::lround(task.duration / task.waypoint_spacing)) + 1;
  record.executed.joint_names = task.robot->movableJointNames();
  record.executed.times.resize(n_waypoints);
  record.executed.waypoints.resize(n_waypoints, task.robot->dof());
  int recorded = 0;
  std::optional<ArmStatus> previous;
  std::optional<InteractionEvent> push_start;
  const int64_t heartbeat_us = 1'000'000;
  const int64_t max_us = std::llround(config_.max_sim_time * 1e6);
  int64_t stop_at = -1;

  while (arm_->utime() < max_us && (stop_at < 0 || arm_->utime() < stop_at)) {
    if (arm_->utime() % heartbeat_us == 0) arm_->commandAlive();  // the planner's HEARTBEAT
    arm_->step();
    if (!arm_->statusDue()) continue;
    const ArmStatus status = arm_->status();

    // The executed trajectory at the task's waypoint times of the first plan's clock.
    if (record.first_plan && previous) {
      while (recorded < n_waypoints) {
        const int64_t target = record.first_plan->start_utime + std::llround(recorded * task.waypoint_spacing * 1e6);
        if (status.utime < target) break;
        const double w = seconds(target - previous->utime) / seconds(status.utime - previous->utime);
        record.executed.times[recorded] = recorded * task.waypoint_spacing;
        record.executed.waypoints.row(recorded) = ((1 - w) * previous->q + w * status.q).transpose();
        ++recorded;
      }
    }
    previous = status;
    record.arm_stopped |= status.mode == ArmMode::kEstop;

    handle(planner_->onStatus(status), record);

    if (auto event = monitor_->process(status).event) {
      if (event->phase == InteractionEvent::Phase::kStart) push_start = event;
      std::vector<BetaReport> reports;
      for (auto& estimator : estimators_) {
        if (auto report = estimator.onInteraction(*event).report) reports.push_back(*report);
      }
      if (reports.size() == estimators_.size()) {
        LoopPush push;
        push.reports = reports;
        if (push_start) {
          push.start_time = push_start->trajectory_time;
          push.duration = seconds(event->utime - push_start->utime);
        }
        if (config_.learn) {
          const ThetaLearnerNode::Result learned = learner_->onEstimate(reports.front());
          push.p_sequential = learned.update.p_sequential;
          push.verdict = learned.verdict;
          if (learned.changed) {
            record.thetas.push_back(*learned.changed);
            handle(planner_->onTheta(*learned.changed), record);
          }
          if (config_.accept_suggestions && learned.verdict && learned.verdict->alarm &&
              learned.verdict->suggestion != MisspecificationMonitor::kUnexplained) {
            accept(learned.verdict->suggestion, record);
          }
        }
        record.pushes.push_back(push);
        if (config_.stop_after_estimates > 0 && static_cast<int>(record.pushes.size()) >= config_.stop_after_estimates) {
          stop_at = arm_->utime();
        }
      }
    }

    const bool judging = human_->pushing() ||
                         (record.first_plan && status.trajectory_time >= 0.0 &&
                          seconds(status.utime - record.first_plan->start_utime) >= config_.human_from);
    if (judging) {
      if (auto wrench = human_->observe(status)) arm_->applyWrench(*wrench);
    }

    if (stop_at < 0 && config_.stop_when_person_stops && human_->stopped() && !human_->pushing() && !monitor_->inPush()) {
      // settle covers the monitor's release of the last push (end_samples) and its estimate.
      stop_at = arm_->utime() + std::llround(config_.settle * 1e6);
    }
    if (stop_at < 0 && planner_->finished()) {
      record.reached_goal = true;
      stop_at = arm_->utime() + std::llround(config_.settle * 1e6);
    }
  }
  // A run cut short (estimate limit, guard) holds the last measured q for the rest.
  for (; recorded < n_waypoints && previous; ++recorded) {
    record.executed.times[recorded] = recorded * task.waypoint_spacing;
    record.executed.waypoints.row(recorded) = previous->q.transpose();
  }
  record.human_pushes = human_->pushes();
  record.sim_time = seconds(arm_->utime());
  record.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return record;
}

}  // namespace phri
