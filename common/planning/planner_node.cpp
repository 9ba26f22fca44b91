#include <phri/planning/planner_node.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include <phri/evaluation/arrival_detector.hpp>
#include <phri/formats/trajectory_file.hpp>

#include <phri/util/error.hpp>

namespace phri {

PlannerNode::PlannerNode(const Task& task, PlannerNodeOptions options)
    : configured_(task),
      task_(task),
      theta_(options.theta),
      options_(std::move(options)),
      file_(options_.state_file) {
  if (theta_.size() != static_cast<Eigen::Index>(task.features.size())) {
    throw InputError("planner θ", "has " + std::to_string(theta_.size()) + " weights for " +
                                      std::to_string(task.features.size()) + " task features");
  }
  struct Saved {
    TimedPlan plan;
    Eigen::VectorXd theta;
    int64_t theta_seq = -1;
    std::optional<TaskSwitch> task;
  };
  const std::optional<Saved> saved = file_.load<Saved>([&](const std::string& path) {
    std::ifstream file(path);
    try {
      const nlohmann::json json = nlohmann::json::parse(file);
      Saved s;
      s.plan.plan_id = json.at("plan_id").get<int64_t>();
      s.plan.start_utime = json.at("start_utime").get<int64_t>();
      s.plan.trajectory = trajectoryFromJson(json.at("trajectory"), path);
      if (s.plan.trajectory.dof() != task_.robot->dof()) throw InputError(path, "a plan for another arm");
      const auto weights = json.at("theta").get<std::vector<double>>();
      if (weights.size() != static_cast<size_t>(theta_.size())) throw InputError(path, "θ of another task");
      s.theta = Eigen::Map<const Eigen::VectorXd>(weights.data(), theta_.size());
      if (!s.theta.allFinite()) throw InputError(path, "non-finite θ");
      s.theta_seq = json.at("theta_seq").get<int64_t>();
      if (json.contains("task")) {
        s.task = taskSwitchFromJson(json.at("task"), task_.robot->dof(), path);
        Eigen::VectorXd theta;
        if (auto problem = initialTheta(*s.task, theta)) throw InputError(path, "saved task" + *problem);
      }
      return s;
    } catch (const nlohmann::json::exception& e) {
      throw InputError(path, std::string("malformed planner state (") + e.what() + ")");
    }
  });
  if (saved && saved->task) {
    initialTheta(*saved->task, theta_);  // checked when loaded
    switchTo(*saved->task);
  }
  if (!planner_) planner_ = std::make_unique<Planner>(task_, options_.planner);
  if (saved) {
    last_plan_id_ = saved->plan.plan_id;
    saved_ = saved->plan;
    saved_theta_ = saved->theta;
    saved_theta_seq_ = saved->theta_seq;
  }
}

std::optional<std::string> PlannerNode::initialTheta(const TaskSwitch& task, Eigen::VectorXd& theta) const {
  theta = options_.theta;
  for (size_t i = 0; i < task.known.size(); ++i) {
    const int index = configured_.findFeature(task.known[i]);
    if (index < 0) return " names feature '" + task.known[i] + "' the workcell's task does not have";
    theta[index] = task.initial_theta[static_cast<Eigen::Index>(i)];
  }
  return std::nullopt;
}

void PlannerNode::switchTo(const TaskSwitch& task) {
  active_ = task;
  task_ = configured_;
  task_.goal_joints = task.goal_joints;
  task_.goal_position = task.goal_position;
  task_.duration = task.duration;
  task_.waypoint_spacing = task.waypoint_spacing;
  planner_ = std::make_unique<Planner>(task_, options_.planner);
  planner_->setProgress(progress_);
}

void PlannerNode::setProgress(Planner::Progress progress) {
  progress_ = std::move(progress);
  planner_->setProgress(progress_);
}

PlannerNode::Result PlannerNode::onTask(const TaskSwitch& task) {
  Result result;
  if (active_ && task.task_id <= active_->task_id) return result;  // a copy of the current task, or an older one
  const std::string what = "TASK " + std::to_string(task.task_id);
  if (auto problem = taskSwitchProblem(task, task_.robot->dof())) {
    result.dropped = what + ": " + *problem;
    return result;
  }
  Eigen::VectorXd theta;
  if (auto problem = initialTheta(task, theta)) {
    result.dropped = what + *problem;
    return result;
  }
  switchTo(task);
  theta_ = theta;  // theta_seq_ stays: the learner's reset θ̂ comes with a higher seq
  current_.reset();
  saved_.reset();
  theta_pending_ = false;
  estopped_ = false;  // a new task is the operator's decision to move again
  last_recovery_utime_ = -1;
  const std::string note = what + " (" + task.name + "): planning to its goal from the arm's state";
  if (!status_) {
    result.note = note + " once the arm reports it";
    return result;
  }
  result = planFrom(*status_, false);
  result.note = note;
  return result;
}

bool PlannerNode::finished() const {
  if (!current_ || !status_) return false;
  return current_->finishedAt(status_->utime);
}

PlannerNode::Result PlannerNode::onStatus(const ArmStatus& status) {
  Result result;
  if (status.q.size() != task_.robot->dof() || !status.q.allFinite()) {
    result.dropped = "ARM_STATUS has a bad configuration";
    return result;
  }
  if (auto reason = clock_.admit(status.utime)) {
    result.dropped = "ARM_STATUS " + *reason;
    return result;
  }
  status_ = status;
  if (first_utime_ < 0) first_utime_ = status.utime;
  if (saved_) {
    // Restarted: if the arm still tracks our last plan, carry on with it.
    if (status.plan_id == saved_->plan_id) {
      current_ = saved_;
      theta_ = saved_theta_;
      theta_seq_ = saved_theta_seq_;
    }
    saved_.reset();
  }
  if (!current_ && 1e-6 * static_cast<double>(status.utime - first_utime_) < options_.start_delay) return result;
  if (!current_ || theta_pending_) {
    theta_pending_ = false;
    return planFrom(status, current_.has_value());
  }
  if (status.mode == ArmMode::kEstop) estopped_ = true;
  // Idle and still without our plan after it ran out: a driver restarted late in the plan.
  // Sending the plan again would be refused as over, so the arm would stay short of the goal.
  // (Still: an arm that has just finished a plan settles onto its end for a moment.)
  const bool stranded = status.mode == ArmMode::kIdle && status.plan_id < current_->plan_id &&
                        current_->finishedAt(status.utime) &&
                        status.dq.cwiseAbs().maxCoeff() < ArrivalCriteria{}.still_velocity;
  if ((status.mode == ArmMode::kHolding || stranded) && !estopped_ && !atGoal(status.q) &&
      (last_recovery_utime_ < 0 || status.utime - last_recovery_utime_ >= kRecoveryPeriodUs)) {
    // The arm refused a plan or its watchdog fired and holds where it is, or it is stranded:
    // plan the rest of the task from there. At most once a second, and never after an ESTOP:
    // resuming after one is the operator's decision (a new θ̂ or a restarted planner).
    last_recovery_utime_ = status.utime;
    // The arm stays where it holds while the plan is made and sent: a cold plan may take
    // longer (×2 in arm time at --speed 2) than the distance its first segment moves allows.
    // It plans the rest of the task at the pace of the plan it left, not the whole task again:
    // a hold near the goal would otherwise take the task's full duration to finish.
    Result recovery = planFrom(status, false, options_.replan_lookahead, recoveryDuration(status.q));
    if (recovery.plan) {
      recovery.note = stranded ? "the arm is idle short of the goal without the current plan: replanned from where it is"
                               : "the arm was holding: replanned from where it is";
    }
    return recovery;
  }
  // The arm still tracks an older plan of ours, or none (the first plan lost): the current one
  // was lost on the way. Or the arm tracks it: a subscriber that started since (a restarted
  // β-estimator, a viewer) has not seen it and cannot place the next push on it. Either way,
  // send it again, at most once a second (the driver takes a copy of a plan it already has as
  // a sign of life only).
  const bool lost = status.plan_id < current_->plan_id && !current_->finishedAt(status.utime);
  const bool tracked = status.plan_id == current_->plan_id;
  if ((status.mode == ArmMode::kTracking || status.mode == ArmMode::kIdle) && (lost || tracked) &&
      status.utime - last_publish_utime_ >= kRepublishPeriodUs) {
    last_publish_utime_ = status.utime;
    result.plan = current_;
    if (lost) {
      result.note = "the arm " +
                    (status.plan_id < 0 ? std::string("tracks no plan") : "still tracks plan " + std::to_string(status.plan_id)) +
                    ": sent plan " + std::to_string(current_->plan_id) + " again (lost on the way?)";
    }
  }
  return result;
}

double PlannerNode::recoveryDuration(const Eigen::VectorXd& q) const {
  double rest = task_.duration;
  if (current_) {
    const Trajectory& plan = current_->trajectory;
    Eigen::Index nearest = 0;
    (plan.waypoints.rowwise() - q.transpose()).rowwise().squaredNorm().minCoeff(&nearest);
    rest = plan.times[plan.numWaypoints() - 1] - plan.times[nearest];
  }
  if (task_.goal_joints) {
    const RobotModel& robot = *task_.robot;
    for (int j = 0; j < robot.dof(); ++j) {
      const double velocity = robot.movableJoint(j).limits.velocity;
      if (velocity > 0.0) rest = std::max(rest, std::abs((*task_.goal_joints)[j] - q[j]) / (0.5 * velocity));
    }
  }
  const double h = task_.waypoint_spacing;
  // Not std::clamp: a task may last less than two spacings.
  return std::min(std::max(h * std::ceil(rest / h - 1e-9), 2.0 * h), task_.duration);
}

bool PlannerNode::atGoal(const Eigen::VectorXd& q) const {
  // The same tolerance as the task's end (ArrivalDetector).
  return task_.goal_joints && (q - *task_.goal_joints).cwiseAbs().maxCoeff() <= ArrivalCriteria{}.position_tolerance;
}

PlannerNode::Result PlannerNode::onTheta(const ThetaState& theta) {
  Result result;
  if (theta.seq <= theta_seq_) return result;  // a republish of what we already use
  if (active_ && theta.utime < active_->utime) {
    result.dropped = "THETA seq " + std::to_string(theta.seq) + " is from before task " + std::to_string(active_->task_id);
    return result;
  }
  Eigen::VectorXd updated = theta_;
  for (size_t i = 0; i < theta.features.size(); ++i) {
    const int index = task_.findFeature(theta.features[i]);
    if (index < 0) {
      result.dropped = "THETA names feature '" + theta.features[i] + "' the task does not have";
      return result;
    }
    updated[index] = theta.theta[i];
  }
  theta_seq_ = theta.seq;
  const bool changed = updated != theta_;
  theta_ = updated;
  if (!changed) return result;
  if (!status_ || !current_) {
    theta_pending_ = true;
    return result;
  }
  if (finished()) {
    result.dropped = "θ̂ changed after the task finished: not replanning";
    return result;
  }
  return planFrom(*status_, current_.has_value());
}

PlannerNode::Result PlannerNode::planFrom(const ArmStatus& status, bool warm, double dwell, double duration) {
  Result result;
  PlanResult plan;
  Trajectory prefix;  // the kept part of the tracked plan, from now to the replan's start
  if (warm && current_) {
    const Trajectory& old = current_->trajectory;
    const double now = std::max(0.0, current_->timeAt(status.utime));
    const int k0 = std::min(old.firstWaypointAfter(now + options_.replan_lookahead), old.numWaypoints() - 1);
    const double t0 = old.times[k0];
    if (t0 - now < 1e-6 || k0 == old.numWaypoints() - 1) {
      result.dropped = "too close to the end of the plan to replan";
      return result;
    }
    std::vector<Eigen::VectorXd> rows{old.positionAt(now)};
    std::vector<double> times{0.0};
    // Skip a waypoint at "now" itself (within rounding): it would make a zero-length segment.
    for (int k = old.firstWaypointAfter(now + 1e-6); k < k0; ++k) {
      rows.push_back(old.waypoints.row(k).transpose());
      times.push_back(old.times[k] - now);
    }
    prefix.joint_names = old.joint_names;
    prefix.times = Eigen::Map<const Eigen::VectorXd>(times.data(), static_cast<Eigen::Index>(times.size()));
    prefix.waypoints.resize(static_cast<Eigen::Index>(rows.size()), old.dof());
    for (size_t r = 0; r < rows.size(); ++r) prefix.waypoints.row(static_cast<Eigen::Index>(r)) = rows[r].transpose();
    // The planner derives its spacing from the seed's first step, which a joined plan (partial
    // first step) does not have: seed it with the tracked plan resampled at the task's spacing
    // on a grid that ends at the plan's end (the goal time), as every kept waypoint does.
    const double end = old.times[old.numWaypoints() - 1];
    const double h = task_.waypoint_spacing;
    const int steps = static_cast<int>(std::floor(end / h + 1e-9));
    Trajectory uniform;
    uniform.joint_names = old.joint_names;
    uniform.times = Eigen::VectorXd::LinSpaced(steps + 1, end - steps * h, end);
    uniform.waypoints.resize(steps + 1, old.dof());
    for (int k = 0; k <= steps; ++k) uniform.waypoints.row(k) = old.positionAt(uniform.times[k]).transpose();
    // prefix, then the new plan from t0 (its first waypoint is the old plan's waypoint k0)
    const auto joined = [&](const Trajectory& tail) {
      const Eigen::Index n = prefix.numWaypoints(), m = tail.numWaypoints();
      Trajectory whole;
      whole.joint_names = tail.joint_names.empty() ? prefix.joint_names : tail.joint_names;
      whole.times.resize(n + m);
      whole.times << prefix.times, (tail.times.array() - tail.times[0] + (t0 - now)).matrix();
      whole.waypoints.resize(n + m, old.dof());
      whole.waypoints << prefix.waypoints, tail.waypoints;
      return whole;
    };
    std::optional<double> early_cost;
    std::optional<std::string> early_save_error;
    Planner::EarlyPlan early;
    if (early_sink_) {
      early = [&](const PlanResult& first) {
        Result sent = adopt(status, joined(first.trajectory), first);
        early_cost = first.cost;
        early_sink_(sent);
        early_save_error = save();  // after it is on its way: the file is for restarts
      };
    }
    const double kept_s = t0 - now;
    plan = planner_->replan(uniform, t0, old.waypoints.row(k0).transpose(), theta_, early);
    if (early_cost) {
      result.result = plan;
      result.save_error = early_save_error;
      if (!plan.usable || !(plan.cost < *early_cost)) {
        if (plan.early_returned) result.note = "kept " + plan.message;
        return result;
      }
      if (plan.time_ms > 500.0 * kept_s) {
        result.dropped = "refined plan came " + std::to_string(plan.time_ms) + " ms after the replan began: too late to replace the early one";
        return result;
      }
      result = adopt(status, joined(plan.trajectory), plan);
      result.save_error = save();
      result.note = "refined the early plan: cost " + std::to_string(*early_cost) + " → " + std::to_string(plan.cost);
      return result;
    }
    if (plan.usable) plan.trajectory = joined(plan.trajectory);
  } else {
    PlanRequest request = planner_->defaultRequest();
    // A person can push the arm a little past a position limit (its driver then holds at the
    // limit): a plan from there starts inside them, which the driver takes within its
    // max_start_deviation of the arm.
    request.start = task_.robot->clampToPositionLimits(status.q);
    request.theta = theta_;
    if (duration > 0.0) request.duration = duration;
    plan = planner_->plan(request);
    if (plan.usable && dwell > 0.0) {
      Trajectory& t = plan.trajectory;
      const Eigen::Index n = t.numWaypoints();
      Eigen::MatrixXd waypoints(n + 1, t.dof());
      waypoints << request.start.transpose(), t.waypoints;
      Eigen::VectorXd times(n + 1);
      times << 0.0, (t.times.array() + dwell).matrix();
      t.waypoints = waypoints;
      t.times = times;
    }
  }
  result.result = plan;
  if (!plan.usable) {
    result.dropped = "plan not usable (" + statusName(plan.status) + ": " + plan.message + "); keeping the current one";
    return result;
  }
  Result adopted = adopt(status, plan.trajectory, plan);
  adopted.save_error = save();
  return adopted;
}

PlannerNode::Result PlannerNode::adopt(const ArmStatus& status, const Trajectory& trajectory, const PlanResult& plan) {
  Result result;
  result.result = plan;
  TimedPlan timed;
  // Ids follow the arm's clock, so they keep increasing across planner restarts.
  timed.plan_id = std::max(status.utime, last_plan_id_ + 1);
  last_plan_id_ = timed.plan_id;
  timed.start_utime = status.utime;
  timed.trajectory = trajectory;
  current_ = timed;
  result.plan = timed;
  last_publish_utime_ = status.utime;
  return result;
}

std::optional<std::string> PlannerNode::save() {
  if (!file_.enabled() || !current_) return std::nullopt;
  nlohmann::json json = {{"plan_id", current_->plan_id},
                         {"start_utime", current_->start_utime},
                         {"theta_seq", theta_seq_},
                         {"theta", std::vector<double>(theta_.data(), theta_.data() + theta_.size())},
                         {"trajectory", trajectoryToJson(current_->trajectory)}};
  if (active_) json["task"] = toJson(*active_);
  return file_.save(json.dump() + "\n");
}

}  // namespace phri
