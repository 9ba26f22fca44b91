#include <phri/planning/planner.hpp>

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <random>

#include <phri/planning/collision_workers.hpp>
#include <phri/util/error.hpp>

namespace phri {

std::string statusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::kConverged: return "converged";
    case PlanStatus::kInfeasible: return "infeasible";
    case PlanStatus::kIterationLimit: return "iteration_limit";
    case PlanStatus::kBadInput: return "bad_input";
    case PlanStatus::kStartInCollision: return "start_in_collision";
    case PlanStatus::kBudgetReached: return "budget_reached";
  }
  return "unknown";
}

namespace {

IpoptSettings nlpSettings(const PlannerOptions& o) {
  IpoptSettings s;
  s.tolerance = 1e-6;
  s.constraint_tolerance = 1e-6;
  s.max_iterations = o.nlp_max_iterations;
  s.limited_memory_hessian = o.nlp_limited_memory;
  s.acceptable_objective_change = o.nlp_acceptable_change;
  s.linear_solver = o.linear_solver;
  return s;
}

CollisionOptions collisionOptions(const PlannerOptions& o) {
  CollisionOptions c;
  c.check_distance = o.mode == PlannerMode::kNlp ? o.nlp_check_distance : o.check_distance;
  c.self_check_distance = o.self_check_distance;
  c.self_collision = o.self_collision;
  return c;
}

}  // namespace

Planner::Planner(const Task& task, PlannerOptions options)
    : task_(task),
      options_(options),
      checker_(std::make_unique<CollisionChecker>(*task.robot, task.scene, collisionOptions(options))),
      qp_solver_(std::make_unique<IpoptSolver>(sqpQpSettings(options))),
      nlp_solver_(std::make_unique<IpoptSolver>(nlpSettings(options))) {
  postcheck_workers_ = std::make_unique<CollisionWorkers>(*checker_, task_.scene, options_.postcheck_threads);
}

Planner::~Planner() = default;

PlanRequest Planner::defaultRequest() const {
  PlanRequest request;
  request.start = task_.start;
  request.goal.joints = task_.goal_joints;
  if (!task_.goal_joints) request.goal.position = task_.goal_position;
  request.duration = task_.duration;
  request.spacing = task_.waypoint_spacing;
  request.theta = Eigen::VectorXd::Zero(static_cast<int>(task_.features.size()));
  if (const int efficiency = task_.findFeature("efficiency"); efficiency >= 0) request.theta[efficiency] = 1.0;
  return request;
}

std::string Planner::validate(const PlanRequest& r) const {
  const RobotModel& robot = *task_.robot;
  const int dof = robot.dof();
  if (r.start.size() != dof || !r.start.allFinite()) return "start must be " + std::to_string(dof) + " finite joint values";
  if (r.theta.size() != static_cast<int>(task_.features.size()) || !r.theta.allFinite()) {
    return "theta must be " + std::to_string(task_.features.size()) + " finite weights, one per task feature";
  }
  if (!(r.duration > 0.0) || !(r.spacing > 0.0) || r.spacing > r.duration || !std::isfinite(r.duration)) {
    return "duration and spacing must be positive, spacing at most the duration";
  }
  if (r.goal.joints.has_value() == r.goal.position.has_value()) return "exactly one goal (joints or position) is needed";
  if (r.goal.joints && (r.goal.joints->size() != dof || !r.goal.joints->allFinite())) {
    return "goal must be " + std::to_string(dof) + " finite joint values";
  }
  if (r.goal.position && !r.goal.position->allFinite()) return "goal position must be finite";
  if (r.goal.orientation) {
    if (!r.goal.position) return "a goal orientation needs a goal position";
    const Eigen::Matrix3d& G = *r.goal.orientation;
    if (!G.allFinite() || (G.transpose() * G - Eigen::Matrix3d::Identity()).norm() > 1e-6 || G.determinant() < 0.0) {
      return "goal orientation must be a rotation matrix";
    }
  }
  for (int j = 0; j < dof; ++j) {
    const JointLimits& limits = robot.movableJoint(j).limits;
    if (!limits.has_position_limits) continue;
    const auto outside = [&](double v) { return v < limits.lower - 1e-9 || v > limits.upper + 1e-9; };
    const auto where = [&](const char* what, double v) {
      return fmt::format("{} joint {} is {:.4f} rad, outside its limits [{:.4f}, {:.4f}]", what, j + 1, v, limits.lower, limits.upper);
    };
    if (outside(r.start[j])) return where("start", r.start[j]);
    if (r.goal.joints && outside((*r.goal.joints)[j])) return where("goal", (*r.goal.joints)[j]);
  }
  if (r.init) {
    if (r.init->cols() != dof || r.init->rows() < 2 || !r.init->allFinite()) return "init must be finite waypoints of " + std::to_string(dof) + " joints";
  }
  return "";
}

std::vector<Eigen::MatrixXd> Planner::seeds(const PlanRequest& r, int N) const {
  const RobotModel& robot = *task_.robot;
  const Eigen::VectorXd end = r.goal.joints ? *r.goal.joints : r.start;
  std::vector<Eigen::MatrixXd> result;
  if (r.init) {
    // Resample the given seed to N waypoints (linear in its index), pinned to the start.
    Eigen::MatrixXd seed(N, robot.dof());
    const int M = static_cast<int>(r.init->rows());
    for (int t = 0; t < N; ++t) {
      const double u = N > 1 ? static_cast<double>(t) * (M - 1) / (N - 1) : 0.0;
      const int i = std::min(static_cast<int>(u), M - 2);
      const double f = u - i;
      seed.row(t) = (1.0 - f) * r.init->row(i) + f * r.init->row(i + 1);
    }
    seed.row(0) = r.start.transpose();
    result.push_back(seed);
  }
  const auto line = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b, int from, int to, Eigen::MatrixXd& w) {
    for (int t = from; t <= to; ++t) {
      const double s = to > from ? static_cast<double>(t - from) / (to - from) : 1.0;
      w.row(t) = ((1.0 - s) * a + s * b).transpose();
    }
  };
  Eigen::MatrixXd straight(N, robot.dof());
  line(r.start, end, 0, N - 1, straight);
  result.push_back(straight);
  // Further seeds: through a mid-point perturbed by a seeded uniform draw, within the limits.
  std::mt19937 rng(options_.seed);
  std::uniform_real_distribution<double> draw(-options_.init_perturbation, options_.init_perturbation);
  while (static_cast<int>(result.size()) < std::max(options_.num_inits, r.init ? 2 : 1)) {
    Eigen::VectorXd mid = 0.5 * (r.start + end);
    for (int j = 0; j < robot.dof(); ++j) {
      mid[j] = robot.movableJoint(j).limits.clamp(mid[j] + draw(rng));
    }
    Eigen::MatrixXd w(N, robot.dof());
    line(r.start, mid, 0, N / 2, w);
    line(mid, end, N / 2, N - 1, w);
    result.push_back(w);
  }
  return result;
}

bool Planner::polishGoal(TrajectoryProblem& problem, Eigen::MatrixXd& w) {
  // Newton steps on the last waypoint alone (least-norm, damped): the ℓ1 SQP meets the goal to
  // its constraint tolerance; this takes it to goal_tolerance without moving anything else.
  if (!problem.goal().position) return false;
  Eigen::VectorXd residual;
  Eigen::MatrixXd jacobian;
  for (int k = 0; k < 20; ++k) {
    problem.goalResidual(w, residual, &jacobian);
    if (residual.norm() < 0.1 * options_.goal_tolerance) return k > 0;
    const Eigen::MatrixXd jjt = jacobian * jacobian.transpose() +
                                1e-9 * Eigen::MatrixXd::Identity(residual.size(), residual.size());
    const Eigen::VectorXd step = -jacobian.transpose() * jjt.ldlt().solve(residual);
    w.row(w.rows() - 1) += step.transpose();
  }
  return true;
}

PostCheck Planner::postCheck(const Eigen::MatrixXd& w, const PlanRequest& r, const StartEscape* escape) {
  PostCheck check;
  const RobotModel& robot = *task_.robot;
  const int dof = robot.dof();
  const auto fail = [&](const std::string& problem) {
    check.passed = false;
    check.problem = problem;
    return check;
  };
  if (w.cols() != dof || w.rows() < 2) return fail("wrong waypoint shape");
  if (!w.allFinite()) return fail("non-finite waypoint");
  if ((w.row(0).transpose() - r.start).lpNorm<Eigen::Infinity>() > 1e-9) return fail("does not start at the start");
  if (escape) {
    const int k = static_cast<int>(escape->segments.size());
    if (w.rows() < k + 2) return fail("too short to leave the safety margin and go on");
    for (int t = 1; t <= k; ++t) {
      if ((w.row(t).transpose() - escape->segments[t - 1].to).lpNorm<Eigen::Infinity>() > 1e-9) {
        return fail("does not leave the safety margin by its way out (waypoint " + std::to_string(t) + ")");
      }
    }
  }
  if (r.goal.joints && (w.row(w.rows() - 1).transpose() - *r.goal.joints).lpNorm<Eigen::Infinity>() > 1e-6) {
    return fail("does not end at the goal configuration");
  }
  if (r.goal.position) {
    TrajectoryKinematics kinematics(robot, task_.frame);
    const FrameSample end = kinematics.at(w.row(w.rows() - 1).transpose(), false);
    if ((end.position - *r.goal.position).norm() > options_.goal_tolerance) return fail("does not reach the goal position");
    if (r.goal.orientation && (end.rotation - *r.goal.orientation).norm() > options_.goal_tolerance) {
      return fail("does not reach the goal orientation");
    }
  }
  const Eigen::VectorXd max_step = TrajectoryProblem::maxStep(robot, r.spacing);
  for (int t = 0; t < w.rows(); ++t) {
    for (int j = 0; j < dof; ++j) {
      const JointLimits& limits = robot.movableJoint(j).limits;
      if (limits.has_position_limits && (w(t, j) < limits.lower - 1e-9 || w(t, j) > limits.upper + 1e-9)) {
        return fail("waypoint " + std::to_string(t) + " joint " + std::to_string(j + 1) + " outside its limits");
      }
      if (t > 0 && std::abs(w(t, j) - w(t - 1, j)) > max_step[j] * (1 + 1e-9)) {
        return fail("segment " + std::to_string(t - 1) + " joint " + std::to_string(j + 1) + " exceeds its velocity limit");
      }
    }
  }
  // Conservative advancement along each segment (CollisionChecker::checkMotion); clearance
  // beyond margin + postcheck_length cannot lengthen a step, so far pairs go unmeasured.
  CollisionChecker::MotionCheckOptions motion;
  motion.scene_margin = options_.margin;
  motion.self_margin = options_.self_margin;
  motion.max_motion = options_.postcheck_length;
  check.scene_clearance = options_.margin + options_.postcheck_length;
  check.self_clearance = options_.self_margin + options_.postcheck_length;
  // The segments are independent: they are spread over the post-check's threads, and the check is
  // put together in their order, so it is the one a single thread would give. The first
  // segment that fails decides; a segment after a failed one is skipped (never one before the
  // first to fail, so that one is always found).
  const int segments = static_cast<int>(w.rows()) - 1;
  std::vector<CollisionChecker::MotionCheck> motions(segments);
  std::atomic<int> first_blocked{segments};
  postcheck_workers_->run(segments, [&](CollisionChecker& checker, int, int t) {
    if (t > first_blocked.load(std::memory_order_relaxed)) return;
    // Waypoint t was checked as the end of segment t − 1. Each segment of a way out of the
    // margin keeps its own start's clearance.
    CollisionChecker::MotionCheckOptions segment = motion;
    if (escape && t < static_cast<int>(escape->segments.size())) {
      segment.scene_margin = escape->segments[t].scene_margin;
      segment.self_margin = escape->segments[t].self_margin;
    }
    motions[t] = checker.checkMotion(w.row(t).transpose(), w.row(t + 1).transpose(), t == 0 ? 0.0 : 1e-12, segment);
    if (!motions[t].clear) {
      int blocked = first_blocked.load();
      while (t < blocked && !first_blocked.compare_exchange_weak(blocked, t)) {
      }
    }
  });
  for (int t = 0; t < segments; ++t) {
    const CollisionChecker::MotionCheck& c = motions[t];
    check.configurations += c.configurations;
    check.scene_clearance = std::min(check.scene_clearance, c.scene);
    check.self_clearance = std::min(check.self_clearance, c.self);
    if (!c.clear) {
      return fail("segment " + std::to_string(t) + " at s=" + std::to_string(c.s) + ": " + checker_->describe(c.pair) +
                  " closer than the margin");
    }
  }
  check.passed = true;
  return check;
}

void Planner::describe(Eigen::MatrixXd w, PostCheck check, const PlanRequest& request, TrajectoryProblem& problem,
                       FeatureSet& all, PlanResult& result) {
  const int N = static_cast<int>(w.rows());
  result.trajectory.joint_names = task_.robot->movableJointNames();
  result.trajectory.times.resize(N);
  for (int t = 0; t < N; ++t) result.trajectory.times[t] = std::min(t * request.spacing, request.duration);
  result.trajectory.times[N - 1] = std::max(request.duration, result.trajectory.times[N - 2] + 1e-9);
  result.check = std::move(check);
  result.cost = problem.cost(w, nullptr);
  result.min_clearance = std::min(result.check.scene_clearance, result.check.self_clearance);
  result.features = all.evaluate(w);
  result.trajectory.waypoints = std::move(w);
}

PlanResult Planner::plan(const PlanRequest& request, const EarlyPlan& early_plan) {
  const auto started = std::chrono::steady_clock::now();
  PlanResult result;
  const auto finish = [&]() -> PlanResult& {
    result.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
    return result;
  };
  if (const std::string problem = validate(request); !problem.empty()) {
    result.status = PlanStatus::kBadInput;
    result.message = problem;
    return finish();
  }
  const int N = static_cast<int>(std::llround(request.duration / request.spacing)) + 1;
  const Clearance start_clearance = checker_->clearance(request.start);
  std::optional<StartEscape> escape;
  std::string start_inside;  // which pair, how close, when the start is inside the margin
  if (start_clearance.scene < options_.margin || start_clearance.self < options_.self_margin) {
    const bool scene = start_clearance.scene < options_.margin;
    const double d = scene ? start_clearance.scene : start_clearance.self;
    start_inside = std::string(d < 0.0 ? "start is in collision: " : "start is inside the safety margin: ") +
                   checker_->describe(scene ? start_clearance.scene_pair : start_clearance.self_pair) + " at " +
                   std::to_string(d) + " m";
    // Leaving it takes the first segments, each at most at the velocity limits, and leaves at
    // least one segment to go on from there.
    std::string why = "a plan of fewer than three waypoints cannot";
    if (N >= 3) {
      EscapeLimits limits;
      limits.max_depth = options_.start_escape_depth;
      limits.max_segments = std::min(options_.start_escape_segments, N - 2);
      limits.max_step = TrajectoryProblem::maxStep(*task_.robot, request.spacing);
      escape = escapeFromMargin(*checker_, request.start, options_.margin, options_.self_margin, options_.margin_buffer,
                                limits, why);
    }
    if (!escape) {
      result.status = PlanStatus::kStartInCollision;
      result.message = start_inside + " (no way out: " + why + ")";
      return finish();
    }
  }
  if (request.goal.joints) {
    const Clearance c = checker_->clearance(*request.goal.joints);
    if (c.scene < options_.margin || c.self < options_.self_margin) {
      result.status = PlanStatus::kInfeasible;
      result.message = "goal configuration is in collision or inside the safety margin: " +
                       checker_->describe(c.scene < options_.margin ? c.scene_pair : c.self_pair);
      return finish();
    }
  }

  // Weights: the efficiency feature's θ (if the task has one) is the smoothness weight.
  std::vector<std::string> names;
  std::vector<double> weights;
  double efficiency_weight = options_.efficiency_weight;
  for (size_t i = 0; i < task_.features.size(); ++i) {
    const std::string& name = task_.features[i]->name();
    if (name == "efficiency") {
      efficiency_weight = request.theta[i];
    } else if (request.theta[i] != 0.0) {
      names.push_back(name);
      weights.push_back(request.theta[i]);
    }
  }
  if (!(efficiency_weight > 0.0)) {
    result.status = PlanStatus::kBadInput;
    result.message = "the efficiency weight must be positive (it makes every convex subproblem strictly convex)";
    return finish();
  }
  if (options_.spacing_invariant_cost && request.spacing != task_.waypoint_spacing) {
    // Φ_i sums φ over waypoints (∝ 1/Δt for one path) and the efficiency term Σ‖Δw‖² is
    // ≈ Δt ∫‖q̇‖² dt: weighed as the integrals they approximate, in units of the task's
    // spacing, the problem keeps its optimum at any N and is unchanged at the task's own.
    const double time_scale = request.spacing / task_.waypoint_spacing;
    for (double& weight : weights) weight *= time_scale;
    efficiency_weight /= time_scale;
  }
  FeatureSet all = task_.featureSet();
  TrajectoryProblem problem(*task_.robot, all.subset(names), Eigen::Map<const Eigen::VectorXd>(weights.data(), weights.size()),
                            efficiency_weight, *checker_, task_.frame, options_, request.start, request.goal, N,
                            request.spacing);
  if (escape) {
    std::vector<Eigen::VectorXd> path;
    for (const EscapeSegment& segment : escape->segments) path.push_back(segment.to);
    problem.fixLeadingSteps(std::move(path));
  }
  const StartEscape* way_out = escape ? &*escape : nullptr;

  const std::vector<Eigen::MatrixXd> candidates = seeds(request, N);
  if (request.init) result.seed_cost = problem.cost(candidates.front(), nullptr);
  // A budgeted replan hands out its first post-checked step that lowers the seed's cost once
  // the budget has run out, and goes on optimising. With early_plan_from_trial the steps are
  // the QPs' proposals, before the SQP evaluates them (cost NaN: the check below computes it).
  // Without a caller to take it there is nothing to check: the SQP runs as without a budget.
  SqpStepObserver observer;
  std::optional<PlanResult> handed_out;  // the early plan, once the caller has it
  if (request.init && request.budget_ms > 0.0 && early_plan) {
    observer = [&](const Eigen::MatrixXd& w, double cost) {
      const double elapsed = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
      if (!std::isnan(result.early_ms) || elapsed < request.budget_ms || cost >= result.seed_cost) return;
      Eigen::MatrixXd polished = w;
      polishGoal(problem, polished);
      PlanResult early;
      PostCheck check = postCheck(polished, request, way_out);
      describe(std::move(polished), std::move(check), request, problem, all, early);
      if (!early.check.passed || !(early.cost < result.seed_cost)) return;
      early.status = PlanStatus::kBudgetReached;
      early.max_violation = std::numeric_limits<double>::quiet_NaN();
      early.message = "budget of " + std::to_string(request.budget_ms) + " ms reached; optimising on";
      early.usable = true;
      early.seed_cost = result.seed_cost;
      // When it is handed out: its post-check is on the way to the arm too.
      early.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
      result.early_ms = early.time_ms;
      result.early_cost = early.cost;
      early_plan(early);
      handed_out = std::move(early);
    };
  }

  bool have = false;
  SqpQpSolution returned_qp;  // the last QP of the SQP whose waypoints are returned
  for (const Eigen::MatrixXd& seed : candidates) {
    ++result.inits_tried;
    const bool warm = request.init && result.inits_tried == 1;
    // A caller's seed (a replan) is usually near a local optimum: start with a smaller box.
    const double trust = warm ? options_.warm_trust_box : options_.trust_box;
    const std::optional<SqpQpSolution> first_qp = warm && !escape ? firstQpStart(seed) : std::nullopt;
    if (progress_) progress_();
    SqpStepObserver on_step = warm ? observer : SqpStepObserver{};
    if (progress_) {
      on_step = [this, budget = std::move(on_step)](const Eigen::MatrixXd& w, double cost) {
        progress_();
        if (budget) budget(w, cost);
      };
    }
    OptimizerOutcome outcome = options_.mode == PlannerMode::kSqp
                                   ? optimizeSqp(problem, seed, *qp_solver_, trust, on_step,
                                                 first_qp ? &*first_qp : nullptr, options_.early_plan_from_trial)
                                   : optimizeNlp(problem, seed, *nlp_solver_);
    if (polishGoal(problem, outcome.waypoints)) outcome.max_violation = maxViolation(problem, outcome.waypoints);
    if (result.inits_tried == 1) {
      result.first_qp_iterations = outcome.first_qp_iterations;
      result.first_qp_from_last_plan = outcome.first_qp_started;
    }
    result.iterations += outcome.iterations;
    result.subproblems += outcome.subproblems;
    result.ipopt_iterations += outcome.ipopt_iterations;
    const PostCheck check = postCheck(outcome.waypoints, request, way_out);
    const bool better = !have || (check.passed && !result.check.passed);
    if (better) {
      have = true;
      result.check = check;
      result.trajectory.waypoints = outcome.waypoints;
      result.max_violation = outcome.max_violation;
      result.stop = outcome.stop;
      result.status = outcome.status == OptimizerStatus::kConverged      ? PlanStatus::kConverged
                      : outcome.status == OptimizerStatus::kIterationLimit ? PlanStatus::kIterationLimit
                                                                           : PlanStatus::kInfeasible;
      result.message = outcome.message;
      returned_qp = std::move(outcome.last_qp);
    }
    if (check.passed) break;
  }
  last_plan_.reset();
  if (result.check.passed && returned_qp.solution.solved && !escape) {
    last_plan_ = LastPlan{result.trajectory.waypoints, std::move(returned_qp)};
  }
  describe(result.trajectory.waypoints, result.check, request, problem, all, result);
  result.usable = result.check.passed && result.status != PlanStatus::kInfeasible;
  if (handed_out && !(result.usable && result.cost < handed_out->cost)) {
    // The arm drives the early plan already; a plan no cheaper must not replace it here either.
    // The SQP's ℓ1 merit also weighs the margin's buffer, which the post-check does not, and a
    // model that misjudges the pairs at the buffer's edge can reject every step after it.
    result.message = "the early plan (cost " + std::to_string(handed_out->cost) + "): the optimisation after it " +
                     (result.usable ? "ended at cost " + std::to_string(result.cost) : "found no usable plan") +
                     " (" + result.message + ")";
    describe(handed_out->trajectory.waypoints, handed_out->check, request, problem, all, result);
    result.max_violation = maxViolation(problem, result.trajectory.waypoints);
    // How the optimisation ended, when it ended usable; else the early plan's own status.
    if (!result.usable) result.status = handed_out->status;
    result.usable = true;
    result.early_returned = true;
    last_plan_.reset();  // its QP is not the early plan's
  }
  if (!result.check.passed) {
    if (result.status == PlanStatus::kConverged) result.status = PlanStatus::kInfeasible;
    result.message += "; post-check failed: " + result.check.problem;
  }
  if (escape) {
    const size_t k = escape->segments.size();
    result.left_margin = start_inside + ", and the first " +
                         (k == 1 ? "segment leaves" : std::to_string(k) + " segments leave") + " the margin";
    result.message += "; " + *result.left_margin;
  }
  return finish();
}

std::optional<SqpQpSolution> Planner::firstQpStart(const Eigen::MatrixXd& seed) const {
  if (!options_.replan_qp_warm_start || !options_.qp_warm_start || !last_plan_) return std::nullopt;
  const Eigen::MatrixXd& last = last_plan_->waypoints;
  const Eigen::Index shift = last.rows() - seed.rows();
  if (shift < 0 || seed.rows() < 2 || last.cols() != seed.cols()) return std::nullopt;
  // The same path from the new start on: the rows stand for the same constraints there.
  if ((last.bottomRows(seed.rows()) - seed).cwiseAbs().maxCoeff() > 1e-9) return std::nullopt;
  return shiftedQpSolution(last_plan_->qp, static_cast<int>(shift), static_cast<int>(seed.cols()));
}

PlanResult Planner::replan(const Trajectory& previous, double now, const Eigen::VectorXd& q_now,
                           const Eigen::VectorXd& theta, const EarlyPlan& early) {
  PlanRequest request = defaultRequest();
  request.start = q_now;
  request.theta = theta;
  if (previous.numWaypoints() >= 2) request.spacing = previous.times[1] - previous.times[0];
  const double end = previous.times[previous.times.size() - 1];
  request.duration = end - now;
  if (!(request.duration >= request.spacing)) request.duration = request.spacing;
  const int N = static_cast<int>(std::llround(request.duration / request.spacing)) + 1;
  Eigen::MatrixXd seed(N, previous.dof());
  for (int t = 0; t < N; ++t) seed.row(t) = previous.positionAt(now + std::min(t * request.spacing, request.duration)).transpose();
  seed.row(0) = q_now.transpose();
  request.init = seed;
  request.budget_ms = options_.replan_budget_ms;
  return plan(request, early);
}

}  // namespace phri
