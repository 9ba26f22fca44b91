# phri-planner: ARM_STATUS + THETA → TRAJECTORY. Paths relative to this file.
channel_prefix: ""
task: ../tasks/default.yaml     # robot, scene, features, goal; its `planner:` section tunes the SQP
# Planner options live in that task's `planner:` section (common/planning/planner_options.hpp),
# among them: linear_solver: ma27 (default: Ipopt's MA27 interface on phri's own sparse LDLᵀ,
# libhsl.so, no MUMPS per-call set-up) or mumps; qp_mu_init: 1e-3 and qp_bound_push: 1e-4
# (Ipopt's start for each QP); qp_warm_start: true with qp_warm_mu_init: 3e-5 and
# qp_warm_bound_push: 3e-3 (each later QP starts from the one before); replan_qp_warm_start:
# true (a replan's first QP starts from the last QP of the plan it replans); warm_trust_box: 0.05
# (rad, first trust region of a replan);
# replan_budget_ms: 1.0 (a replan sends its first checked, cheaper plan after this, then the
# converged one if better; 0: converged only); early_plan_from_trial: true (that plan may be a
# QP's step the SQP has not judged yet); substep_row_window (m, collision rows per
# sub-step); spacing_invariant_cost: true (the same problem at any number of waypoints);
# start_escape_depth: 0.1 (m: a start inside the safety margin by up to this, with no capsule's
# axis inside an obstacle, gets a plan whose first segments leave it; 0: such starts are refused); start_escape_segments: 4 (segments that
# way out may take); missed_pair_shrink: 1 (pairs a rejected step met beyond check_distance join the model and the
# trust box is tried again; 0: the box shrinks by trust_shrink alone); postcheck_threads: 2 (the
# post-check's segments on this many threads; 1: the planner's own).
initial_theta: {efficiency: 1.0}  # weights before any THETA (features not named: 0)
start_delay: 1.0                # s of arm time before the first plan: the torque monitor measures its bias while the arm is still
replan_lookahead: 1.0           # s of the tracked plan kept before a replan takes over
# auth_key_file: command.key  # set: sign every TRAJECTORY (the arm's key; docs/security.md)
state_file: phri-planner-state.json  # last plan and its θ̂ (beside this file): a restarted planner carries on with it
