// The SQP's convex model of the trajectory problem.
#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <set>
#include <tuple>

#include <phri/planning/collision.hpp>
#include <phri/planning/ipopt_solver.hpp>
#include <phri/planning/optimizers.hpp>
#include <phri/planning/planner.hpp>
#include <phri/planning/sqp_model.hpp>
#include <phri/planning/trajectory_problem.hpp>
#include <phri/task/task_file.hpp>
#include "planning_support.hpp"

namespace phri {
namespace {

using test::kLowA;
using test::kLowB;
using test::list;
using test::writeTask;

/// The table feature's problem at 11 waypoints from kLowA to kLowB, and its straight line
/// through the table (violated collision terms, far ones, velocity rows).
struct TableLineProblem {
  test::TempDir dir;
  Task task = loadTask(writeTask(dir, kLowA, "goal: " + list(kLowB)));
  CollisionChecker checker{*task.robot, task.scene, {0.08, 0.025, true}};
  PlannerOptions options;

  TrajectoryProblem problem() { return problem(options); }
  TrajectoryProblem problem(const PlannerOptions& with) {
    PlanningGoal goal;
    goal.joints = kLowB;
    return TrajectoryProblem(*task.robot, task.featureSet().subset({"table"}), Eigen::VectorXd::Constant(1, 0.5), 1.0,
                             checker, task.frame, with, kLowA, goal, 11, 1.0);
  }
  SqpIterate straightLine(TrajectoryProblem& problem) {
    SqpIterate at;
    at.x = problem.variables(task.straightLine().waypoints);
    evaluateIterate(problem, at, true);
    return at;
  }
};

TEST(SqpModel, PresolveLeavesTheQpSolutionUnchanged) {
  TableLineProblem fixture;
  PlannerOptions without = fixture.options;
  without.qp_presolve = false;
  TrajectoryProblem presolved = fixture.problem(), full = fixture.problem(without);
  SqpIterate at = fixture.straightLine(full);
  ASSERT_GT(at.violation, 0.05);
  IpoptSettings tight;
  tight.tolerance = tight.constraint_tolerance = 1e-10;
  tight.linear_solver = "ma27";
  IpoptSolver solver(tight);
  for (const double trust : {0.02, 0.1, 0.3}) {
    SparseQp small, large;
    buildConvexModel(presolved, at, 10.0, trust, small);
    buildConvexModel(full, at, 10.0, trust, large);
    EXPECT_LT(small.numConstraints(), large.numConstraints()) << "trust " << trust;
    const IpoptOutcome a = solver.solve(small, Eigen::VectorXd::Zero(small.n));
    const IpoptOutcome b = solver.solve(large, Eigen::VectorXd::Zero(large.n));
    ASSERT_TRUE(a.solved && b.solved) << a.status << " / " << b.status;
    const int n = full.numVariables();
    EXPECT_NEAR(small.value(a.x), large.value(b.x), 1e-7) << "trust " << trust;
    EXPECT_LT((a.x.head(n) - b.x.head(n)).lpNorm<Eigen::Infinity>(), 1e-5) << "trust " << trust;
  }
}

// After an accepted step the SQP models the problem at the new iterate: most rows stand for
// the same constraints as before. Started from the previous model's solution (rows matched by
// what they stand for), the new model reaches as good a step as from a cold start, in fewer
// interior-point iterations.
TEST(SqpModel, TheModelAfterAStepStartedFromThePreviousSolutionReachesAsGoodAStepSooner) {
  TableLineProblem fixture;
  const PlannerOptions& options = fixture.options;
  TrajectoryProblem problem = fixture.problem();
  IpoptSolver solver(sqpQpSettings(options));
  const double penalty = 10.0, trust = 0.1;
  const int n = problem.numVariables();
  SqpIterate at = fixture.straightLine(problem);
  SparseQp qp;
  std::vector<ConvexModelRow> rows, previous_rows;
  buildConvexModel(problem, at, penalty, trust, qp, &previous_rows);
  ASSERT_EQ(previous_rows.size(), static_cast<size_t>(qp.numConstraints()));
  IpoptOutcome previous = solver.solve(qp, Eigen::VectorXd::Zero(qp.n));
  ASSERT_TRUE(previous.solved) << previous.status;
  long cold_iterations = 0, warm_iterations = 0;
  for (int step = 0; step < 4; ++step) {  // the SQP's next steps, each model solved both ways
    at.x += previous.x.head(n);
    evaluateIterate(problem, at, true);
    buildConvexModel(problem, at, penalty, trust, qp, &rows);
    const IpoptOutcome cold = solver.solve(qp, Eigen::VectorXd::Zero(qp.n));
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(qp.n);
    IpoptDualStart duals = dualStartFrom(previous_rows, previous, rows, qp, n, false, 1.0, x0);
    EXPECT_EQ(x0, Eigen::VectorXd::Zero(qp.n)) << "a model at a new iterate starts its step at 0";
    duals.push = options.qp_warm_bound_push;
    duals.mu_init = options.qp_warm_mu_init;
    const IpoptOutcome warm = solver.solve(qp, x0, &duals);
    ASSERT_TRUE(cold.solved && warm.solved) << cold.status << " / " << warm.status;
    const double cold_value = modelValue(problem, at, penalty, qp, cold.x), warm_value = modelValue(problem, at, penalty, qp, warm.x);
    EXPECT_LT(warm_value, cold_value + 1e-3 * std::abs(cold_value) + 1e-4) << "step " << step;
    cold_iterations += cold.iterations;
    warm_iterations += warm.iterations;
    previous = warm;
    std::swap(previous_rows, rows);
  }
  EXPECT_LT(warm_iterations, cold_iterations);
}

/// The SQP's path from the table line, converged, and the same problem on the rest of that path
/// from waypoint `shift` with the table weighed `weight`: a replan's seed and model.
struct ReplanOnTheRestOfThePath {
  TableLineProblem fixture;
  TrajectoryProblem plan = fixture.problem();
  OptimizerOutcome planned;
  Eigen::MatrixXd rest;

  ReplanOnTheRestOfThePath(int shift, double weight, IpoptSolver& solver) {
    planned = optimizeSqp(plan, fixture.task.straightLine().waypoints, solver);
    rest = planned.waypoints.bottomRows(planned.waypoints.rows() - shift);
    PlanningGoal goal;
    goal.joints = kLowB;
    replan.emplace(*fixture.task.robot, fixture.task.featureSet().subset({"table"}), Eigen::VectorXd::Constant(1, weight),
                   1.0, fixture.checker, fixture.task.frame, fixture.options, rest.row(0).transpose(), goal,
                   static_cast<int>(rest.rows()), 1.0);
  }
  std::optional<TrajectoryProblem> replan;
};

TEST(SqpModel, TheLastQpShiftedToTheRestOfThePathStandsForTheRowsOfItsModelThere) {
  IpoptSolver solver(sqpQpSettings(PlannerOptions{}));
  const int shift = 3;
  ReplanOnTheRestOfThePath path(shift, 0.5, solver);
  ASSERT_EQ(path.planned.status, OptimizerStatus::kConverged) << path.planned.message;
  const SqpQpSolution& last = path.planned.last_qp;
  ASSERT_TRUE(last.solution.solved) << "a converged SQP keeps the QP it stopped on";
  ASSERT_EQ(last.num_step_variables, path.plan.numVariables());

  // The last QP at the plan's waypoints, and the model on the rest of them in the same box.
  TrajectoryProblem& replan = *path.replan;
  SqpIterate at_plan, at_rest;
  at_plan.x = path.plan.variables(path.planned.waypoints);
  at_rest.x = replan.variables(path.rest);
  evaluateIterate(path.plan, at_plan, true);
  evaluateIterate(replan, at_rest, true);
  SparseQp qp_plan, qp_rest;
  std::vector<ConvexModelRow> rows_plan, rows_rest;
  const double trust = path.fixture.options.warm_trust_box;
  buildConvexModel(path.plan, at_plan, 10.0, trust, qp_plan, &rows_plan);
  buildConvexModel(replan, at_rest, 10.0, trust, qp_rest, &rows_rest);
  const IpoptOutcome solved = solver.solve(qp_plan, Eigen::VectorXd::Zero(qp_plan.n));
  ASSERT_TRUE(solved.solved);

  const int dof = replan.dof();
  const SqpQpSolution shifted = shiftedQpSolution({rows_plan, solved, path.plan.numVariables()}, shift, dof);
  ASSERT_EQ(shifted.num_step_variables, replan.numVariables());
  const auto identity = [](const ConvexModelRow& row) { return std::make_tuple(row.kind, row.segment, row.item, row.s); };
  std::set<std::tuple<ConvexModelRow::Kind, int, int, double>> expected, got;
  for (const ConvexModelRow& row : rows_rest) expected.insert(identity(row));
  for (const ConvexModelRow& row : shifted.rows) got.insert(identity(row));
  EXPECT_EQ(got, expected) << "the plan's rows from waypoint " << shift << " on are the rest's rows";
  EXPECT_LT(shifted.rows.size(), rows_plan.size());

  // Waypoint t's step and multipliers are the plan's waypoint t + shift's; each slack keeps its row's.
  EXPECT_EQ(shifted.solution.x.head(replan.numVariables()), solved.x.segment(shift * dof, replan.numVariables()));
  EXPECT_EQ(shifted.solution.lower_bound_multipliers.head(replan.numVariables()),
            solved.lower_bound_multipliers.segment(shift * dof, replan.numVariables()));
  int collision_rows = 0;
  for (size_t i = 0; i < shifted.rows.size(); ++i) {
    const ConvexModelRow& row = shifted.rows[i];
    const auto same = std::find_if(rows_plan.begin(), rows_plan.end(), [&](const ConvexModelRow& old) {
      return old.kind == row.kind && old.item == row.item && old.s == row.s && old.segment == row.segment + shift;
    });
    ASSERT_NE(same, rows_plan.end());
    const auto k = static_cast<Eigen::Index>(same - rows_plan.begin());
    EXPECT_EQ(shifted.solution.constraint_multipliers[static_cast<Eigen::Index>(i)], solved.constraint_multipliers[k]);
    if (row.kind != ConvexModelRow::kCollision) continue;
    ++collision_rows;
    EXPECT_EQ(shifted.solution.lower_bound_multipliers[row.slack], solved.lower_bound_multipliers[same->slack]);
  }
  EXPECT_GT(collision_rows, 0);
}

TEST(SqpModel, AReplansFirstQpStartedFromThePlansLastQpReachesAsGoodAStepSooner) {
  const PlannerOptions options;
  IpoptSolver solver(sqpQpSettings(options));
  long cold_iterations = 0, warm_iterations = 0;
  for (const int shift : {2, 3, 5}) {
    // A correction that doubles the table's weight, replanned on the rest of the path.
    ReplanOnTheRestOfThePath path(shift, 1.0, solver);
    ASSERT_TRUE(path.planned.last_qp.solution.solved);
    TrajectoryProblem& replan = *path.replan;
    SqpIterate at;
    at.x = replan.variables(path.rest);
    evaluateIterate(replan, at, true);
    SparseQp qp;
    std::vector<ConvexModelRow> rows;
    buildConvexModel(replan, at, options.initial_penalty, options.warm_trust_box, qp, &rows);
    const IpoptOutcome cold = solver.solve(qp, Eigen::VectorXd::Zero(qp.n));
    const SqpQpSolution start = shiftedQpSolution(path.planned.last_qp, shift, replan.dof());
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(qp.n);
    IpoptDualStart duals = dualStartFrom(start.rows, start.solution, rows, qp, replan.numVariables(), false, 1.0, x0);
    duals.push = options.qp_warm_bound_push;
    duals.mu_init = options.qp_warm_mu_init;
    const IpoptOutcome warm = solver.solve(qp, x0, &duals);
    ASSERT_TRUE(cold.solved && warm.solved) << cold.status << " / " << warm.status;
    const double cold_value = modelValue(replan, at, options.initial_penalty, qp, cold.x);
    const double warm_value = modelValue(replan, at, options.initial_penalty, qp, warm.x);
    EXPECT_LT(warm_value, cold_value + 1e-3 * std::abs(cold_value) + 1e-4) << "shift " << shift;
    EXPECT_LT(cold_value, -1e-3) << "the correction leaves the old path improvable";
    cold_iterations += cold.iterations;
    warm_iterations += warm.iterations;
  }
  EXPECT_LT(warm_iterations, cold_iterations);
}

TEST(SqpModel, TheModelValueHasItsSlacksAtTheirOptimum) {
  // At Δ = 0 the model is the merit's penalty on the violation; at an inexact interior-point
  // solution, whose slacks sit above their optimum, it is below the QP objective.
  TableLineProblem fixture;
  TrajectoryProblem problem = fixture.problem();
  SqpIterate at = fixture.straightLine(problem);
  ASSERT_GT(at.violation, 0.05);
  const double penalty = 10.0;
  SparseQp qp;
  buildConvexModel(problem, at, penalty, 0.1, qp);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(qp.n);
  EXPECT_NEAR(modelValue(problem, at, penalty, qp, zero), penalty * at.violation, 1e-12);
  IpoptSettings loose;
  loose.tolerance = 1e-2;
  loose.linear_solver = "ma27";
  IpoptSolver solver(loose);
  const IpoptOutcome solved = solver.solve(qp, zero);
  ASSERT_TRUE(solved.solved) << solved.status;
  const double exact = modelValue(problem, at, penalty, qp, solved.x);
  EXPECT_LT(exact, qp.value(solved.x));
  EXPECT_LT(exact, penalty * at.violation);
}

// A trial step that moves a link into a pair farther than the check distance at the iterate is
// judged on a constraint the model did not have (at the straight line through the table, in a
// box of 0.5 and 0.8 rad). Once those pairs are measured at the iterate too, the model has a row
// for each of their sub-steps, with the pair's true value there; in the 0.8 rad box its step
// then violates them less than half as much.
TEST(SqpModel, PairsATrialMetBeyondTheCheckDistanceJoinTheModelAndTheStepInTheSameBoxAvoidsThem) {
  TableLineProblem fixture;
  IpoptSolver solver(sqpQpSettings(fixture.options));
  const double penalty = 10.0;
  for (const double trust : {0.5, 0.8}) {
    TrajectoryProblem problem = fixture.problem();
    const int n = problem.numVariables();
    SqpIterate at = fixture.straightLine(problem);
    // The QP's step in this box, judged on the iterate's sub-steps as the SQP does.
    const auto trialStep = [&] {
      SparseQp qp;
      buildConvexModel(problem, at, penalty, trust, qp);
      const IpoptOutcome solved = solver.solve(qp, Eigen::VectorXd::Zero(qp.n));
      EXPECT_TRUE(solved.solved) << solved.status;
      SqpIterate trial;
      trial.x = at.x + solved.x.head(n);
      problem.freezeSubsteps(at.w, 1.0, 1);
      evaluateIterate(problem, trial, true);
      problem.unfreezeSubsteps();
      return trial;
    };
    std::set<std::pair<int, int>> modelled, missed;
    for (const CollisionTerm& term : at.terms) modelled.insert({term.segment, term.pair});
    const SqpIterate first = trialStep();
    double before = 0.0;
    for (const CollisionTerm& term : first.terms) {
      if (term.value > 0.0 && !modelled.count({term.segment, term.pair})) {
        missed.insert({term.segment, term.pair});
        before += term.value;
      }
    }
    ASSERT_FALSE(missed.empty()) << "trust " << trust << ": the trial met no pair the model lacked";

    const size_t terms_before = at.terms.size();
    for (const auto& [segment, pair] : missed) {
      EXPECT_TRUE(problem.measurePair(segment, pair));
      EXPECT_FALSE(problem.measurePair(segment, pair)) << "measured once";
    }
    evaluateIterate(problem, at, true);
    EXPECT_GE(at.terms.size(), terms_before + missed.size());
    for (const auto& key : missed) {
      bool found = false;
      for (const CollisionTerm& term : at.terms) {
        if (std::make_pair(term.segment, term.pair) != key) continue;
        found = true;
        const CollisionOptions& reach = fixture.checker.options();
        const double check = fixture.checker.pairs()[term.pair].self() ? reach.self_check_distance : reach.check_distance;
        EXPECT_LT(term.value, problem.margin(term.pair) + fixture.options.margin_buffer - check + 1e-12)
            << "a measured pair beyond the check distance keeps its true value";
      }
      EXPECT_TRUE(found) << "segment " << key.first << ", " << fixture.checker.describe(key.second);
    }
    double after = 0.0;
    for (const CollisionTerm& term : trialStep().terms) {
      if (term.value > 0.0 && missed.count({term.segment, term.pair})) after += term.value;
    }
    if (trust > 0.6) {
      EXPECT_LT(after, 0.5 * before) << "trust " << trust;
    } else {
      // The pair (a self pair 2.8 cm apart) linearised at the iterate promises no contact in
      // this box: the step is the same, and the SQP, finding no new pair, shrinks the box.
      EXPECT_LE(after, before + 1e-9) << "trust " << trust;
    }
    problem.clearMeasuredPairs();
    evaluateIterate(problem, at, true);
    EXPECT_EQ(at.terms.size(), terms_before) << "cleared: the pairs beyond the check distance are left out again";
  }
}

/// Two iterates' collision terms agree entry by entry, in order.
void expectSameTerms(const SqpIterate& full, const SqpIterate& refreshed, const std::string& what) {
  ASSERT_EQ(refreshed.terms.size(), full.terms.size()) << what;
  for (size_t i = 0; i < full.terms.size(); ++i) {
    const CollisionTerm &a = full.terms[i], &b = refreshed.terms[i];
    EXPECT_EQ(b.segment, a.segment) << what << ", term " << i;
    EXPECT_EQ(b.pair, a.pair) << what << ", term " << i;
    EXPECT_EQ(b.s, a.s) << what << ", term " << i;
    EXPECT_EQ(b.value, a.value) << what << ", term " << i;
    EXPECT_EQ(b.gradient, a.gradient) << what << ", term " << i;
  }
  EXPECT_EQ(refreshed.violation, full.violation) << what;
}

TEST(SqpModel, RefreshingTheSegmentsAStepChangedGivesTheTermsOfAFullEvaluation) {
  TableLineProblem fixture;
  TrajectoryProblem problem = fixture.problem();
  const SqpIterate at = fixture.straightLine(problem);
  // A step that lengthens the segments around waypoint 5 (more sub-steps there, not elsewhere),
  // judged on the iterate's grid as the SQP judges a trial.
  SqpIterate step;
  step.x = at.x;
  for (int j = 0; j < problem.dof(); ++j) step.x[problem.index(5, j)] += 0.3;
  problem.freezeSubsteps(at.w, 1.0, 1);
  evaluateIterate(problem, step, true);
  const std::vector<int> changed = problem.segmentsOffTheGrid(step.w);
  problem.unfreezeSubsteps();
  EXPECT_EQ(changed, (std::vector<int>{4, 5}));
  EXPECT_TRUE(problem.segmentsOffTheGrid(step.w).empty()) << "unfrozen, the grid is the path's own";

  SqpIterate full = step;
  evaluateIterate(problem, full, true);
  refreshIterate(problem, step, changed);
  expectSameTerms(full, step, "after a step that changed two segments' sub-steps");

  // A pair joins the model in one segment: refreshing that segment gives its terms too.
  const int far_pair = [&] {
    for (int pair = 0; pair < static_cast<int>(fixture.checker.pairs().size()); ++pair) {
      bool modelled = false;
      for (const CollisionTerm& term : full.terms) modelled |= term.segment == 7 && term.pair == pair;
      if (!modelled) return pair;
    }
    return -1;
  }();
  ASSERT_GE(far_pair, 0);
  ASSERT_TRUE(problem.measurePair(7, far_pair));
  refreshIterate(problem, step, {7});
  evaluateIterate(problem, full, true);
  expectSameTerms(full, step, "after a pair joined segment 7");
  problem.clearMeasuredPairs();
}

}  // namespace
}  // namespace phri
