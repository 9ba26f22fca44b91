#pragma once
/// @file
/// Parameters of the trajectory planner, with defaults from TrajOpt (Schulman et al., IJRR 2014,
/// Algorithm 1 and section 6) as collected in docs/reference.md. A task file may override any of
/// them in a `planner:` section with the same names (visit()).

#include <string>

#include <phri/planning/collision.hpp>
#include <phri/util/schema.hpp>

namespace phri {

enum class PlannerMode {
  kSqp,  ///< TrajOpt's ℓ1-penalty SQP, each convex subproblem a QP solved by Ipopt
  kNlp,  ///< the whole problem as one NLP in Ipopt (nonlinear collision and goal rows)
};

std::string modeName(PlannerMode mode);
/// "sqp" | "nlp"; throws InputError naming `input` otherwise.
PlannerMode parseMode(const std::string& text, const std::string& input);

struct PlannerOptions {
  PlannerMode mode = PlannerMode::kSqp;

  // Collision (TrajOpt section 4).
  double margin = 0.02;           ///< robot–scene safety margin the plan must keep, m
  double self_margin = 0.01;      ///< robot–robot safety margin, m
  double margin_buffer = 0.005;   ///< the optimiser aims for margin + buffer, so fine post-checks pass
  /// A start inside the margin by up to this much (m below it) gets a plan whose first
  /// segments leave the margin, each never closer than its start (start_escape.hpp); deeper
  /// starts, starts with a capsule's axis inside an obstacle, and every start inside it with 0,
  /// are refused (PlanStatus::kStartInCollision).
  double start_escape_depth = 0.1;
  /// Segments the way out may take (at most the plan's waypoints less two).
  int start_escape_segments = 4;
  double check_distance = 0.08;   ///< pairs farther apart are not linearised, m (TrajOpt's d_check)
  double self_check_distance = 0.025;  ///< the same for robot–robot pairs, m
  double substep_length = 0.03;   ///< no robot point moves farther between checked sub-steps, m
  /// Longest sub-step of the independent post-check, m of motion bound; shorter steps follow
  /// from the clearance left (conservative advancement), which alone makes the check exact.
  double postcheck_length = 0.03;
  /// Threads the post-check's segments are spread over (the caller's and this less one, kept
  /// for the planner's life): a replan's early plan is post-checked on the way from a push to
  /// the arm, while the other services wait for it. 1: the caller's thread alone. The check
  /// does not depend on it (docs/benchmarks.md, "The post-check on two threads").
  int postcheck_threads = 2;
  bool self_collision = true;
  /// m: a collision row for every checked sub-step of a pair whose value is within this of the
  /// pair's worst sub-step in the segment (0: the worst alone). With the worst alone the
  /// constraint is a max over sub-steps: a step that leaves a pair's worst sub-step clear
  /// pushes its neighbour (usually the next waypoint) into the buffer, which the model could
  /// not see, and the ratio test rejects it however small the trust box (docs/benchmarks.md).
  double substep_row_window = 1e9;

  // Objective: Σ θ_i Φ_i + efficiency_weight · Σ‖w_{t+1} − w_t‖² when the task lists no
  // efficiency feature (with one, its θ is the weight).
  double efficiency_weight = 1.0;
  /// Weigh the features and the efficiency term as the time integrals they approximate, in
  /// units of the task's waypoint spacing, so a plan at another spacing (another N for the
  /// same duration) solves the same problem; at the task's spacing nothing changes.
  bool spacing_invariant_cost = true;

  // TrajOpt's SQP (Algorithm 1): trust region and ℓ1 penalty.
  double trust_box = 0.1;          ///< initial trust region half-width, rad
  /// The same from a caller's seed (a warm replan): its plan is near a local optimum, and a
  /// 0.1 rad box on every joint moved links into pairs the QP could not see (first QP rejected
  /// in most replans, then ~6 QPs to grow back from 0.01 rad).
  /// 0.05: 49 instead of 55 Ipopt iterations per warm replan (12 benchmark problems).
  double warm_trust_box = 0.05;
  double min_trust_box = 1e-4;     ///< below this the step is too small to improve: stop
  double trust_shrink = 0.1;
  /// After a rejected step whose trial violated pairs the model lacked (farther than the check
  /// distance at the iterate), those pairs join the model for the rest of the SQP, linearised
  /// at the iterate, and the box is multiplied by this instead of trust_shrink: the model,
  /// not the box, was wrong. 0: the pairs stay out and the box shrinks. 1 (the box tried
  /// again): cold plans ×0.90–0.96 CPU in 10 % fewer QPs, warm replans unchanged
  /// (docs/benchmarks.md, "Pairs a rejected trial met").
  double missed_pair_shrink = 1.0;
  double trust_expand = 1.5;
  double improve_ratio_threshold = 0.25;  ///< accept a step when actual/predicted exceeds this
  double min_approx_improve = 1e-4;       ///< stop when the model improves less (absolute)
  double min_approx_improve_frac = 1e-3;  ///< … or less than this fraction of the merit
  /// Ipopt's tolerance on each QP: the ratio test absorbs inexact steps, and the last digits
  /// cost interior-point iterations (1e-4 took the cold median from 1.6 s to 0.7 s).
  double qp_tolerance = 1e-4;
  /// Ipopt's linear solver for QPs and NLPs: "ma27" (phri's libhsl.so, a sparse LDLᵀ without
  /// MUMPS's per-call set-up) or "mumps".
  std::string linear_solver = "ma27";
  /// Ipopt's start for each QP: barrier parameter and push into the bounds. The QPs start at
  /// Δ = 0 with the hinge slacks at 0, near the optimum's active set: with 1e-3 / 1e-4 they
  /// take ~6.6 interior-point iterations instead of ~10 (0.1 / 1e-2, Ipopt's defaults).
  double qp_mu_init = 1e-3;
  /// Leave out the QP rows no step in the trust box can make active (exact). Besides the work
  /// saved, the interior point's duality gap at its tolerance grows with the number of rows:
  /// without them each QP's model value comes out up to ~5e-3 higher, the size of the
  /// improvements the SQP decides on.
  bool qp_presolve = true;
  double qp_bound_push = 1e-4;
  /// Start each QP after the SQP's first from the previous QP's multipliers (and, after a
  /// rejected step, its step): Ipopt's warm_start_init_point. Chosen on seed 1 of
  /// phri_bench_planner and checked on seeds 2 and 3 (docs/benchmarks.md, "QP warm start").
  bool qp_warm_start = true;
  double qp_warm_mu_init = 3e-5;     ///< barrier parameter of a warm-started QP
  double qp_warm_bound_push = 3e-3;  ///< how far its start and multipliers are pushed inside
  /// With qp_warm_start: a replan seeded with the rest of the planner's last plan (the same
  /// waypoints from the new start on) starts its first QP from that plan's last QP, its rows
  /// matched across the shift of the waypoints (docs/benchmarks.md, "A replan's first QP").
  bool replan_qp_warm_start = true;
  double initial_penalty = 10.0;   ///< μ, ℓ1 penalty on constraint violation
  double penalty_scale = 10.0;
  int max_penalty_increases = 5;
  int max_sqp_iterations = 40;     ///< convexifications per penalty level
  double constraint_tolerance = 1e-4;  ///< max violation accepted at the end (m, rad)
  /// ms a warm replan optimises before it hands out its first plan that passes the post-check
  /// and costs less than the plan it replaces (Planner::EarlyPlan); it then goes on to
  /// convergence. 0: no budget. Chosen from docs/benchmarks.md ("Replan budget").
  double replan_budget_ms = 1.0;
  /// The early plan may be a QP's step before the SQP evaluates it for its ratio test: the
  /// post-check and the true cost, not the model, decide whether it goes out, so it does not
  /// wait for the step's collision terms (docs/benchmarks.md, "An early plan before its step is
  /// judged"). Off: the first accepted step.
  bool early_plan_from_trial = true;

  // Full-NLP mode.
  int nlp_max_iterations = 300;
  bool nlp_limited_memory = false;  ///< L-BFGS instead of the constant Gauss–Newton Hessian
  /// Ipopt has no trust region: rows of distant pairs must carry gradients, or a full step
  /// lands inside an obstacle it could not see (measured: 0.08 m stalled in restoration).
  double nlp_check_distance = 0.3;
  /// Stop once feasible and the objective changes by less than this over 10 iterations: the
  /// min-over-sub-steps rows are nonsmooth and Ipopt's dual infeasibility stalls near 0.1.
  double nlp_acceptable_change = 1e-2;

  // Goal.
  double goal_tolerance = 1e-6;    ///< end-effector goal position, m (joint goals are exact)

  // Seeds.
  // Seeds after the straight line are tried only when it fails, so they cost nothing on the
  // plans it gives. Mid-points ±0.6 rad off the straight line mostly end in its local minimum
  // (a link through the obstacle); ±1.5 rad reach other ways round, and six seeds planned
  // every problem of 10 held-out bench seeds (docs/benchmarks.md, "Seeds after the straight line").
  int num_inits = 6;               ///< seeds tried in turn until one passes the post-check
  unsigned seed = 1;               ///< for the perturbed seeds
  double init_perturbation = 1.5;  ///< rad, amplitude of a perturbed seed's mid-point

  /// The keys of a task file's `planner:` section (util/schema.hpp).
  template <class V>
  void visit(V& v) {
    using namespace schema;
    v.parsed("mode", mode, parseMode);
    v("margin", margin, nonNegative());
    v("self_margin", self_margin, nonNegative());
    v("margin_buffer", margin_buffer, nonNegative());
    v("start_escape_depth", start_escape_depth, nonNegative());
    v("start_escape_segments", start_escape_segments, atLeast(1));
    v("check_distance", check_distance, positive());
    v("self_check_distance", self_check_distance, positive());
    v("substep_length", substep_length, positive());
    v("postcheck_length", postcheck_length, positive());
    v("postcheck_threads", postcheck_threads, atLeast(1) & atMost(64));
    v("self_collision", self_collision);
    v("substep_row_window", substep_row_window, nonNegative());
    v("efficiency_weight", efficiency_weight, nonNegative());
    v("spacing_invariant_cost", spacing_invariant_cost);
    v("trust_box", trust_box, positive());
    v("warm_trust_box", warm_trust_box, positive());
    v("min_trust_box", min_trust_box, positive());
    v("trust_shrink", trust_shrink, positive() & below(1.0));
    v("missed_pair_shrink", missed_pair_shrink, nonNegative() & atMost(1.0));
    v("trust_expand", trust_expand, atLeast(1.0));
    v("improve_ratio_threshold", improve_ratio_threshold, positive());
    v("min_approx_improve", min_approx_improve, nonNegative());
    v("min_approx_improve_frac", min_approx_improve_frac, nonNegative());
    v("qp_tolerance", qp_tolerance, positive());
    v("linear_solver", linear_solver, oneOf({"ma27", "mumps"}));
    v("qp_mu_init", qp_mu_init, positive());
    v("qp_presolve", qp_presolve);
    v("qp_bound_push", qp_bound_push, positive() & below(0.5));
    v("qp_warm_start", qp_warm_start);
    v("qp_warm_mu_init", qp_warm_mu_init, positive());
    v("qp_warm_bound_push", qp_warm_bound_push, positive() & below(0.5));
    v("replan_qp_warm_start", replan_qp_warm_start);
    v("early_plan_from_trial", early_plan_from_trial);
    v("initial_penalty", initial_penalty, positive());
    v("penalty_scale", penalty_scale, above(1.0));
    v("max_penalty_increases", max_penalty_increases, nonNegative());
    v("max_sqp_iterations", max_sqp_iterations, atLeast(1));
    v("constraint_tolerance", constraint_tolerance, positive());
    v("replan_budget_ms", replan_budget_ms, nonNegative());
    v("nlp_max_iterations", nlp_max_iterations, atLeast(1));
    v("nlp_limited_memory", nlp_limited_memory);
    v("nlp_check_distance", nlp_check_distance, positive());
    v("nlp_acceptable_change", nlp_acceptable_change, nonNegative());
    v("goal_tolerance", goal_tolerance, positive());
    v("num_inits", num_inits, atLeast(1));
    v("seed", seed);
    v("init_perturbation", init_perturbation, nonNegative());
    v.require(check_distance > margin + margin_buffer, "check_distance", "must exceed margin plus margin_buffer");
    v.require(self_check_distance > self_margin + margin_buffer, "self_check_distance",
              "must exceed self_margin plus margin_buffer");
  }
};

}  // namespace phri
