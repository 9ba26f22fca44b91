#pragma once
/// @file
/// The trajectory planner: minimises θ̂ᵀΦ(ξ) plus the efficiency term subject to start, goal,
/// joint position and velocity limits and collision avoidance (TrajOpt, Schulman et al., IJRR
/// 2014), seeds it (warm start from a previous plan, or several seeds), and hands back a plan
/// only after an independent post-check.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include <phri/planning/optimizers.hpp>
#include <phri/planning/planner_options.hpp>
#include <phri/planning/start_escape.hpp>
#include <phri/task/task_file.hpp>

namespace phri {

class CollisionWorkers;

enum class PlanStatus {
  kConverged,        ///< optimiser converged and the post-check passed
  kInfeasible,       ///< constraints could not be met (e.g. unreachable goal, goal in collision)
  kIterationLimit,   ///< optimiser stopped on its iteration limit
  kBadInput,         ///< request inconsistent with the task (sizes, non-finite, limits)
  kStartInCollision,  ///< the start is in collision or inside the safety margin
  kBudgetReached     ///< a budgeted replan's early plan (post-checked); optimisation went on
};
std::string statusName(PlanStatus status);

struct PlanRequest {
  Eigen::VectorXd start;          ///< rad; waypoint 0
  PlanningGoal goal;
  double duration = 20.0;         ///< s
  double spacing = 0.5;           ///< s between waypoints
  Eigen::VectorXd theta;          ///< one weight per task feature, in the task's order
  std::optional<Eigen::MatrixXd> init;  ///< seed waypoints (rows), e.g. the previous plan
  /// ms after which a replan from `init` hands out (Planner::EarlyPlan) the first plan that
  /// passes the post-check and costs less than the seed, then goes on optimising; ≤ 0: none.
  double budget_ms = 0.0;
};

/// Result of the independent check of a finished trajectory.
struct PostCheck {
  bool passed = false;
  std::string problem;            ///< why it failed, empty when passed
  /// Smallest robot–scene and robot–robot signed distances found, m; exact below margin +
  /// postcheck_length, that bound otherwise (farther pairs cannot change the check's steps).
  double scene_clearance = 0.0;
  double self_clearance = 0.0;
  int configurations = 0;         ///< configurations checked
};

struct PlanResult {
  PlanStatus status = PlanStatus::kBadInput;
  std::string message;
  bool usable = false;            ///< post-check passed; only then use `trajectory`
  Trajectory trajectory;
  int iterations = 0;             ///< accepted SQP steps (SQP) or Ipopt iterations (NLP)
  int subproblems = 0;            ///< Ipopt solves
  /// Set when the start was inside the safety margin and the plan's first segments leave it
  /// (start_escape.hpp): which pair, how close, in how many segments ("start is inside the
  /// safety margin: … at … m, and the first segment leaves the margin").
  std::optional<std::string> left_margin;
  long ipopt_iterations = 0;      ///< interior-point iterations, all solves
  int inits_tried = 0;
  double time_ms = 0.0;
  double cost = 0.0;              ///< θ̂ᵀΦ + efficiency term
  /// Largest violation of the SQP's constraints (collision rows, goal), m / rad. NaN in an early
  /// plan as handed out: measuring it would lie on the way to the arm, and the post-check judges.
  double max_violation = 0.0;
  double min_clearance = 0.0;     ///< min(scene − margin, self − self margin) + margin: the smallest distance, m
  PostCheck check;
  Eigen::VectorXd features;       ///< Φ per task feature
  /// The caller's seed (`init`, resampled) under the request's θ, as `cost`; NaN without one.
  double seed_cost = std::numeric_limits<double>::quiet_NaN();
  SqpStop stop = SqpStop::kIterationLimit;  ///< why the SQP of the returned plan stopped
  /// The first seed's SQP: its first QP's Ipopt iterations, and whether that QP started from
  /// the last QP of the plan this one replans (replan_qp_warm_start).
  int first_qp_iterations = 0;
  bool first_qp_from_last_plan = false;
  /// A budgeted replan's early plan, when it handed one out: ms after the start, and its cost.
  double early_ms = std::numeric_limits<double>::quiet_NaN();
  double early_cost = std::numeric_limits<double>::quiet_NaN();
  /// The result is the early plan: the optimisation after it found no usable plan that costs
  /// less (its ℓ1 merit also weighs the margin's buffer, which the post-check does not).
  bool early_returned = false;
};

/// Plans for one task (robot, scene, features). Holds the collision model and Ipopt
/// applications; not thread-safe.
class Planner {
 public:
  Planner(const Task& task, PlannerOptions options = {});
  ~Planner();

  const PlannerOptions& options() const { return options_; }
  /// The task's own request: its start, goal, timing, and θ = 1 for efficiency, 0 otherwise.
  PlanRequest defaultRequest() const;

  /// Receives a budgeted replan's early plan (usable, cheaper than the seed) while the planner
  /// goes on optimising; plan() then returns a cheaper plan, or this one (early_returned).
  /// Without one, a budget changes nothing.
  using EarlyPlan = std::function<void(const PlanResult&)>;

  PlanResult plan(const PlanRequest& request, const EarlyPlan& early = {});

  /// Called from within plan() and replan() before each seed and after each SQP step (each QP's
  /// proposal with early_plan_from_trial, else each accepted step): a service that plans inside
  /// its message handler can show that it is alive during a plan of seconds (its HEARTBEAT
  /// feeds the arm's watchdog). It sees progress, not time, so a planner stuck inside one QP
  /// stays silent.
  using Progress = std::function<void()>;
  void setProgress(Progress progress) { progress_ = std::move(progress); }
  /// Replans from time `now` of `previous` at configuration `q_now` with new weights: the
  /// remaining part of `previous` (resampled at the request's spacing, first waypoint q_now)
  /// is the seed; cold seeds follow only if it fails. The budget is the options'
  /// replan_budget_ms.
  PlanResult replan(const Trajectory& previous, double now, const Eigen::VectorXd& q_now, const Eigen::VectorXd& theta,
                    const EarlyPlan& early = {});

  /// Independent check: finite, start and goal, joint and velocity limits, and collision-free
  /// with the margins along every segment by conservative advancement (a sub-step is never
  /// longer than the clearance left allows, at most postcheck_length of robot motion).
  /// With `escape`, waypoints 1…k must be its segments' ends, and those segments keep their
  /// margins instead.
  PostCheck postCheck(const Eigen::MatrixXd& waypoints, const PlanRequest& request,
                      const StartEscape* escape = nullptr);

  CollisionChecker& checker() { return *checker_; }

 private:
  std::string validate(const PlanRequest& request) const;
  std::vector<Eigen::MatrixXd> seeds(const PlanRequest& request, int num_waypoints) const;
  /// Moves the last waypoint onto a position goal; true when it moved.
  bool polishGoal(TrajectoryProblem& problem, Eigen::MatrixXd& waypoints);
  /// Fills `result`'s trajectory, post-check, cost, clearance and features (of `all`, the
  /// task's features) for `waypoints`.
  void describe(Eigen::MatrixXd waypoints, PostCheck check, const PlanRequest& request, TrajectoryProblem& problem,
                FeatureSet& all, PlanResult& result);

  /// The first QP's start for an SQP from `seed` (N waypoints): the last plan's last QP when
  /// `seed` is the rest of that plan, null otherwise.
  std::optional<SqpQpSolution> firstQpStart(const Eigen::MatrixXd& seed) const;

  /// The waypoints of the last plan handed back and its SQP's last QP (SqpQpSolution).
  struct LastPlan {
    Eigen::MatrixXd waypoints;
    SqpQpSolution qp;
  };

  Task task_;
  PlannerOptions options_;
  std::optional<LastPlan> last_plan_;
  Progress progress_;
  std::unique_ptr<CollisionChecker> checker_;
  std::unique_ptr<CollisionWorkers> postcheck_workers_;  ///< checker_ and its copies on threads
  std::unique_ptr<IpoptSolver> qp_solver_, nlp_solver_;
};

}  // namespace phri
