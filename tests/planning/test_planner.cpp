// The planner's guarantees on the JACO table scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <phri/config/planner_options_file.hpp>
#include <phri/features/trajectory_kinematics.hpp>
#include <phri/planning/collision.hpp>
#include <phri/planning/planner.hpp>
#include <phri/task/task_file.hpp>
#include "planning_support.hpp"

namespace phri {
namespace {

using test::kGoal;
using test::kInTable;
using test::kLowA;
using test::kLowB;
using test::kStart;
using test::list;
using test::vec;
using test::writeTask;

double minClearanceAlong(CollisionChecker& checker, const Eigen::MatrixXd& w, int substeps) {
  double worst = 1e9;
  for (int t = 0; t + 1 < w.rows(); ++t) {
    for (int k = 0; k <= substeps; ++k) {
      const double s = static_cast<double>(k) / substeps;
      const Eigen::VectorXd q = ((1 - s) * w.row(t) + s * w.row(t + 1)).transpose();
      worst = std::min(worst, checker.clearance(q).scene);
    }
  }
  return worst;
}

TEST(Planner, MeetsStartAndJointGoalExactlyOnThePapersTask) {
  const Task task = loadTask(test::defaultTask());
  Planner planner(task);
  PlanRequest request = planner.defaultRequest();
  request.theta[task.featureSet().find("table")] = 0.5;
  const PlanResult result = planner.plan(request);
  ASSERT_TRUE(result.usable) << statusName(result.status) << ": " << result.message;
  EXPECT_EQ(result.status, PlanStatus::kConverged);
  const Eigen::MatrixXd& w = result.trajectory.waypoints;
  ASSERT_EQ(w.rows(), 41);
  EXPECT_LT((w.row(0).transpose() - kStart).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_LT((w.row(40).transpose() - kGoal).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_GE(result.min_clearance, planner.options().self_margin);
  EXPECT_DOUBLE_EQ(result.trajectory.times[40], 20.0);
}

TEST(Planner, MeetsAnEndEffectorGoalPositionTo1e6) {
  const Task task = loadTask(test::defaultTask());
  Planner planner(task);
  PlanRequest request = planner.defaultRequest();
  request.goal.joints.reset();
  request.goal.position = Eigen::Vector3d(-0.465, 0.290, 0.695);  // the authors' goal, link 7 origin
  request.duration = 10.0, request.spacing = 1.0;
  const PlanResult result = planner.plan(request);
  ASSERT_TRUE(result.usable) << statusName(result.status) << ": " << result.message;
  TrajectoryKinematics kinematics(*task.robot, task.frame);
  const Eigen::Vector3d end = kinematics.at(result.trajectory.waypoints.bottomRows<1>().transpose(), false).position;
  EXPECT_LT((end - *request.goal.position).norm(), 1e-6);
  EXPECT_LT((result.trajectory.waypoints.row(0).transpose() - kStart).norm(), 1e-12);
}

TEST(Planner, MeetsAnEndEffectorPoseGoalTo1e6) {
  // A pose link 7 reaches within a quarter turn of its start orientation: position and
  // orientation at the start with joints 1, 5 and 6 turned by 0.5 rad.
  const Task task = loadTask(test::defaultTask());
  TrajectoryKinematics kinematics(*task.robot, task.frame);
  const FrameSample target = kinematics.at(kStart + vec({0.5, 0, 0, 0, 0.5, 0.5, 0}), false);
  Planner planner(task);
  PlanRequest request = planner.defaultRequest();
  request.goal.joints.reset();
  request.goal.position = target.position;
  request.goal.orientation = target.rotation;
  request.duration = 10.0, request.spacing = 1.0;
  const PlanResult result = planner.plan(request);
  ASSERT_TRUE(result.usable) << statusName(result.status) << ": " << result.message;
  const FrameSample end = kinematics.at(result.trajectory.waypoints.bottomRows<1>().transpose(), false);
  EXPECT_LT((end.position - target.position).norm(), 1e-6);
  EXPECT_LT((end.rotation - target.rotation).norm(), 1e-6);
  // A rotation that is not one is bad input.
  request.goal.orientation = 2.0 * target.rotation;
  EXPECT_EQ(planner.plan(request).status, PlanStatus::kBadInput);
}

TEST(Planner, StraightLineSeedThroughTheTableBecomesCollisionFree) {
  test::TempDir dir;
  const Task task = loadTask(writeTask(dir, kLowA, "goal: " + list(kLowB)));
  Planner planner(task);
  ASSERT_LT(minClearanceAlong(planner.checker(), task.straightLine().waypoints, 20), -0.05);
  // The straight line fails the independent post-check…
  EXPECT_FALSE(planner.postCheck(task.straightLine().waypoints, planner.defaultRequest()).passed);
  // …and the planner, seeded with it, leaves the table alone.
  const PlanResult result = planner.plan(planner.defaultRequest());
  ASSERT_TRUE(result.usable) << statusName(result.status) << ": " << result.message;
  EXPECT_GE(minClearanceAlong(planner.checker(), result.trajectory.waypoints, 50), planner.options().margin);
  EXPECT_GE(result.check.scene_clearance, planner.options().margin);
}

TEST(Planner, GoesAroundAKnownObstacleBetweenStartAndGoal) {
  // A 20 cm box where the straight line's end effector passes half-way.
  const Task plain = loadTask(test::defaultTask());
  TrajectoryKinematics kinematics(*plain.robot, plain.frame);
  const Eigen::Vector3d middle = kinematics.at(plain.straightLine().waypoints.row(20).transpose(), false).position;
  test::TempDir dir;
  const std::string box = "  - name: obstacle\n    shape: box\n    half_extents: [0.1, 0.1, 0.1]\n    pose: {xyz: [" +
                          std::to_string(middle.x()) + ", " + std::to_string(middle.y()) + ", " +
                          std::to_string(middle.z()) + "]}\n    collision: true\n";
  const Task task = loadTask(writeTask(dir, kStart, "goal: " + list(kGoal), box, "", 20.0, 1.0));
  Planner planner(task);
  ASSERT_LT(minClearanceAlong(planner.checker(), task.straightLine().waypoints, 10), 0.0);
  const PlanResult result = planner.plan(planner.defaultRequest());
  ASSERT_TRUE(result.usable) << statusName(result.status) << ": " << result.message;
  EXPECT_GE(minClearanceAlong(planner.checker(), result.trajectory.waypoints, 50), planner.options().margin);
  // Around it: the hand's path keeps out of the box (plus the hand's radius).
  double closest = 1e9;
  for (int t = 0; t < result.trajectory.numWaypoints(); ++t) {
    const Eigen::Vector3d p = kinematics.at(result.trajectory.waypoints.row(t).transpose(), false).position;
    closest = std::min(closest, ((p - middle).cwiseAbs() - Eigen::Vector3d::Constant(0.1)).cwiseMax(0.0).norm());
  }
  EXPECT_GT(closest, 0.04);
}

TEST(Planner, LargerTableWeightLowersTheEndEffectorHeightProfile) {
  const Task task = loadTask(test::defaultTask());
  Planner planner(task);
  const int table = task.featureSet().find("table");
  TrajectoryKinematics kinematics(*task.robot, task.frame);
  std::vector<double> mean_height;
  for (double theta : {0.0, 0.5}) {
    PlanRequest request = planner.defaultRequest();
    request.duration = 10.0, request.spacing = 1.0;
    request.theta[table] = theta;
    const PlanResult result = planner.plan(request);
    ASSERT_TRUE(result.usable) << theta << ": " << result.message;
    double sum = 0.0;
    for (int t = 1; t + 1 < result.trajectory.numWaypoints(); ++t) {
      sum += kinematics.at(result.trajectory.waypoints.row(t).transpose(), false).position.z();
    }
    mean_height.push_back(sum / (result.trajectory.numWaypoints() - 2));
  }
  EXPECT_LT(mean_height[1], mean_height[0] - 0.05) << mean_height[0] << " → " << mean_height[1];
}

TEST(Planner, UnreachableGoalPositionIsReportedInfeasibleNotPlanned) {
  test::TempDir dir;
  const Task task = loadTask(writeTask(dir, kStart, "goal_position: [3.0, 0.0, 0.5]", "", "  num_inits: 1\n"));
  Planner planner(task, loadPlannerOptions(task.source));
  const PlanResult result = planner.plan(planner.defaultRequest());
  EXPECT_FALSE(result.usable);
  EXPECT_EQ(result.status, PlanStatus::kInfeasible) << statusName(result.status) << ": " << result.message;
  EXPECT_GT(result.max_violation, 1.0);
}

TEST(Planner, StartInCollisionIsReportedWithoutPlanning) {
  const Task task = loadTask(test::defaultTask());
  Planner planner(task);
  PlanRequest request = planner.defaultRequest();
  request.start = kInTable;
  const PlanResult result = planner.plan(request);
  EXPECT_EQ(result.status, PlanStatus::kStartInCollision);
  EXPECT_FALSE(result.usable);
  EXPECT_NE(result.message.find("table"), std::string::npos) << result.message;
  // Far deeper than start_escape_depth: no plan leaves it (the next test has the starts that do).
  EXPECT_NE(result.message.find("no way out: deeper than"), std::string::npos) << result.message;
  EXPECT_EQ(result.subproblems, 0);
}

// A person may press the arm toward the table and let go there, or a simulated arm may sink
// into a table it cannot touch (a soak found one held 15 mm inside it, and every plan refused).
// A start inside the margin gets a plan whose first segment leaves it, never closer to the
// table than the start; the rest keeps the margin. Deeper than start_escape_depth, or with it
// 0, the start is refused as before.
TEST(Planner, AStartInsideTheSafetyMarginGetsAPlanWhoseFirstSegmentLeavesIt) {
  const Task task = loadTask(test::defaultTask());
  Planner planner(task);
  CollisionChecker& checker = planner.checker();
  // Configurations on the joint-space line from kLowA (clear) toward kInTable, at a clearance.
  const auto towardTheTable = [&](double clearance) {
    double clear = 0.0, inside = 1.0;
    for (int k = 0; k < 40; ++k) {
      const double s = 0.5 * (clear + inside);
      (checker.clearance((1 - s) * kLowA + s * kInTable).scene > clearance ? clear : inside) = s;
    }
    return Eigen::VectorXd((1 - clear) * kLowA + clear * kInTable);
  };
  ASSERT_GT(checker.clearance(kLowA).scene, planner.options().margin);
  for (const double depth : {0.012, -0.015}) {  // 8 mm into the margin; 15 mm into the table
    PlanRequest request = planner.defaultRequest();
    request.start = towardTheTable(depth);
    const double start_clearance = checker.clearance(request.start).scene;
    ASSERT_NEAR(start_clearance, depth, 1e-3);
    const PlanResult result = planner.plan(request);
    ASSERT_TRUE(result.usable) << depth << ": " << statusName(result.status) << ": " << result.message;
    EXPECT_NE(result.message.find("the first segment leaves the margin"), std::string::npos) << result.message;
    ASSERT_TRUE(result.left_margin);
    EXPECT_NE(result.left_margin->find("table"), std::string::npos) << *result.left_margin;
    const Eigen::MatrixXd& w = result.trajectory.waypoints;
    EXPECT_LT((w.row(0).transpose() - request.start).lpNorm<Eigen::Infinity>(), 1e-12);
    EXPECT_GE(minClearanceAlong(checker, w.topRows(2), 200), start_clearance - 2e-4) << depth << ": closer than the start";
    EXPECT_GE(checker.clearance(w.row(1).transpose()).scene, planner.options().margin + planner.options().margin_buffer - 1e-9);
    EXPECT_GE(minClearanceAlong(checker, w.bottomRows(w.rows() - 1), 50), planner.options().margin) << depth;
    ASSERT_TRUE(request.goal.joints);
    EXPECT_LT((w.row(w.rows() - 1).transpose() - *request.goal.joints).lpNorm<Eigen::Infinity>(), 1e-6);
  }
  PlannerOptions refuse = planner.options();
  refuse.start_escape_depth = 0.0;
  Planner strict(task, refuse);
  PlanRequest request = strict.defaultRequest();
  request.start = towardTheTable(0.012);
  const PlanResult refused = strict.plan(request);
  EXPECT_EQ(refused.status, PlanStatus::kStartInCollision) << refused.message;
  EXPECT_NE(refused.message.find("inside the safety margin"), std::string::npos) << refused.message;
  EXPECT_EQ(refused.subproblems, 0);
  EXPECT_FALSE(refused.left_margin);
}

TEST(Planner, BadRequestsAreBadInput) {
  const Task task = loadTask(test::defaultTask());
  Planner planner(task);
  PlanRequest request = planner.defaultRequest();
  request.theta = Eigen::VectorXd::Ones(2);
  EXPECT_EQ(planner.plan(request).status, PlanStatus::kBadInput);
  request = planner.defaultRequest();
  request.start[1] = 0.1;  // joint 2 below its lower limit 0.820
  EXPECT_EQ(planner.plan(request).status, PlanStatus::kBadInput);
  request = planner.defaultRequest();
  request.theta.setZero();  // no efficiency weight: the subproblems are not strictly convex
  EXPECT_EQ(planner.plan(request).status, PlanStatus::kBadInput);
}

TEST(Planner, WarmReplanAfterAThetaChangeStartsFromThePreviousPlan) {
  const Task task = loadTask(test::defaultTask());
  Planner planner(task);
  PlanRequest request = planner.defaultRequest();
  request.duration = 10.0, request.spacing = 1.0;
  const int table = task.featureSet().find("table");
  request.theta[table] = 0.3;
  const PlanResult cold = planner.plan(request);
  ASSERT_TRUE(cold.usable) << cold.message;
  // A correction at t = 3 s nudges θ_table; replan from the state the arm is in.
  const Eigen::VectorXd q_now = cold.trajectory.positionAt(3.0);
  Eigen::VectorXd theta = request.theta;
  theta[table] = 0.35;
  const PlanResult warm = planner.replan(cold.trajectory, 3.0, q_now, theta);
  ASSERT_TRUE(warm.usable) << warm.message;
  EXPECT_EQ(warm.trajectory.numWaypoints(), 8);
  EXPECT_LT((warm.trajectory.waypoints.row(0).transpose() - q_now).norm(), 1e-12);
  EXPECT_LT((warm.trajectory.waypoints.bottomRows<1>().transpose() - kGoal).norm(), 1e-6);
  EXPECT_EQ(warm.inits_tried, 1);
  EXPECT_LT(warm.ipopt_iterations, cold.ipopt_iterations);
}

/// A box of phri_bench_planner's random scenes: half extents, centre, yaw about z.
void addBox(Task& task, const char* name, Eigen::Vector3d half_extents, Eigen::Vector3d xyz, double yaw) {
  SceneObject object;
  object.name = name;
  object.shape = SceneObject::Shape::kBox;
  object.collision = true;
  object.half_extents = half_extents;
  object.pose.translation() = xyz;
  object.pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  task.scene.objects.push_back(object);
}

/// The default task with three boxes over the table and a start and goal among them: a seeded
/// problem of phri_bench_planner's set (seed 1, problem 0), whose cold plan ends pressed
/// against the boxes with collision terms at margin + buffer.
Task boxedTask() {
  Task task = loadTask(test::defaultTask());
  addBox(task, "box0", {0.099932836082569157, 0.038968711344061421, 0.14190688336417984},
         {-0.53664909285669138, -0.12410312860486883, 0.018044488149084603}, 2.1040692404392956);
  addBox(task, "box1", {0.051929145916212262, 0.089241764284138853, 0.14226468872456161},
         {-0.62373252886278441, -0.0678565274352807, 0.16227408143286817}, 1.6789108048911885);
  addBox(task, "box2", {0.060148899915886178, 0.062004336649368365, 0.13967544270689974},
         {-0.35621621893010808, 0.33406708264670371, 0.36956389748263019}, 2.52193707547594);
  task.start = vec({1.7487288640196188, 1.90470939615847, 0.57526608113260602, 3.5088690212096632, 2.6259098861567218,
                    2.6108906111299381, 5.1081980606374717});
  task.goal_joints = vec({2.2397273687951551, 1.262514169674982, 0.90014802066398247, 5.3987836937878333,
                          3.6227854868010563, 4.5051755240688927, 3.9162598577982943});
  return task;
}

/// `planner`'s cold plan of boxedTask() with θ_table 0.1, and the θ of one correction after it
/// (θ_table + 0.1), for a replan at t = 5 s.
PlanResult coldPlanBeforeACorrection(Planner& planner, const Task& task, Eigen::VectorXd& corrected) {
  PlanRequest request = planner.defaultRequest();
  const int table = task.featureSet().find("table");
  request.theta[table] = 0.1;
  corrected = request.theta;
  corrected[table] += 0.1;
  return planner.plan(request);
}

/// A planner's replan at t = 5 s of its cold plan after that correction (coldPlanBeforeACorrection),
/// each early plan it hands out appended to `early`.
PlanResult replanAfterACorrection(const Task& task, const PlannerOptions& options, std::vector<PlanResult>& early) {
  Planner planner(task, options);
  Eigen::VectorXd theta;
  const PlanResult cold = coldPlanBeforeACorrection(planner, task, theta);
  EXPECT_TRUE(cold.usable) << cold.message;
  return planner.replan(cold.trajectory, 5.0, cold.trajectory.positionAt(5.0), theta,
                        [&](const PlanResult& plan) { early.push_back(plan); });
}

TEST(Planner, AWarmReplanAfterAThetaChangeLowersTheCostUnderTheNewTheta) {
  // With a row for the worst sub-step of each pair alone (window 0), this replan's steps were
  // all rejected: each pushed the next sub-step of a pair, unseen by the model, into the
  // buffer, and the planner returned the previous plan unchanged.
  const Task task = boxedTask();
  PlannerOptions worst_only;
  worst_only.substep_row_window = 0.0;
  worst_only.replan_budget_ms = 0.0;
  Planner pressed(task, worst_only);
  Eigen::VectorXd theta;
  const PlanResult cold = coldPlanBeforeACorrection(pressed, task, theta);
  ASSERT_TRUE(cold.usable) << cold.message;
  PlannerOptions every_substep = worst_only;
  every_substep.substep_row_window = PlannerOptions().substep_row_window;
  Planner planner(task, every_substep);
  const PlanResult warm = planner.replan(cold.trajectory, 5.0, cold.trajectory.positionAt(5.0), theta);
  ASSERT_TRUE(warm.usable) << warm.message;
  EXPECT_GT(warm.iterations, 0);
  EXPECT_LT(warm.cost, warm.seed_cost - 1e-4) << "the replan did not answer the correction";
}

TEST(Planner, ABudgetedReplanHandsOutACheckedCheaperPlanEarlyThenConverges) {
  const Task task = boxedTask();
  PlannerOptions options;
  options.replan_budget_ms = 1e-6;  // hand out the first checked, cheaper step
  Planner planner(task, options);
  Eigen::VectorXd theta;
  const PlanResult cold = coldPlanBeforeACorrection(planner, task, theta);
  ASSERT_TRUE(cold.usable) << cold.message;
  EXPECT_TRUE(std::isnan(cold.early_ms)) << "cold plans have no budget";
  std::vector<PlanResult> early;
  const PlanResult warm = planner.replan(cold.trajectory, 5.0, cold.trajectory.positionAt(5.0), theta,
                                         [&](const PlanResult& plan) { early.push_back(plan); });
  ASSERT_TRUE(warm.usable) << warm.message;
  ASSERT_EQ(early.size(), 1u);
  EXPECT_TRUE(early[0].usable);
  EXPECT_TRUE(early[0].check.passed);
  EXPECT_EQ(early[0].status, PlanStatus::kBudgetReached);
  EXPECT_TRUE(std::isnan(early[0].max_violation)) << "an early plan's violation is not measured";
  EXPECT_LT(early[0].cost, warm.seed_cost);
  EXPECT_LE(warm.cost, early[0].cost);
  EXPECT_EQ(warm.early_cost, early[0].cost);
  EXPECT_LE(warm.early_ms, warm.time_ms);
  EXPECT_LT((early[0].trajectory.waypoints.row(0) - warm.trajectory.waypoints.row(0)).norm(), 1e-12);

  // Without a budget nothing is handed out early, and the plan is the same converged one
  // (replanned, as above, by the planner of the plan it replans: its first QP starts there).
  options.replan_budget_ms = 0.0;
  Planner unbudgeted(task, options);
  ASSERT_TRUE(coldPlanBeforeACorrection(unbudgeted, task, theta).usable);
  early.clear();
  const PlanResult plain = unbudgeted.replan(cold.trajectory, 5.0, cold.trajectory.positionAt(5.0), theta,
                                             [&](const PlanResult& plan) { early.push_back(plan); });
  EXPECT_TRUE(early.empty());
  EXPECT_TRUE(std::isnan(plain.early_ms));
  EXPECT_NEAR(plain.cost, warm.cost, 1e-9);
}

TEST(Planner, AnEarlyPlanFromAnUnjudgedStepIsCheckedAndCheaperAndLeavesTheConvergedPlanAsItWas) {
  // early_plan_from_trial: the post-check and the true cost, not the SQP's ratio test, decide
  // whether a QP's step goes out early; the SQP itself goes on as without it.
  const Task task = boxedTask();
  const auto replanned = [&](bool from_trial, std::vector<PlanResult>& early) {
    PlannerOptions options;
    options.replan_budget_ms = 1e-6;
    options.early_plan_from_trial = from_trial;
    return replanAfterACorrection(task, options, early);
  };
  std::vector<PlanResult> early_trial, early_step;
  const PlanResult from_trial = replanned(true, early_trial), from_step = replanned(false, early_step);
  ASSERT_TRUE(from_trial.usable && from_step.usable) << from_trial.message << " / " << from_step.message;
  ASSERT_EQ(early_trial.size(), 1u);
  ASSERT_EQ(early_step.size(), 1u);
  EXPECT_TRUE(early_trial[0].check.passed);
  EXPECT_EQ(early_trial[0].status, PlanStatus::kBudgetReached);
  EXPECT_LT(early_trial[0].cost, from_trial.seed_cost);
  EXPECT_EQ(from_trial.trajectory.waypoints, from_step.trajectory.waypoints) << "the SQP went another way";
  EXPECT_EQ(from_trial.ipopt_iterations, from_step.ipopt_iterations);
}

TEST(Planner, AReplanOfItsOwnPlanStartsItsFirstQpFromThatPlansLastQp) {
  const Task task = boxedTask();
  PlannerOptions options;
  options.replan_budget_ms = 0.0;
  const auto replanned = [&](const PlannerOptions& with, bool plans_first) {
    Planner planner(task, with);
    Eigen::VectorXd theta;
    Planner other(task, with);
    const PlanResult cold = coldPlanBeforeACorrection(plans_first ? planner : other, task, theta);
    EXPECT_TRUE(cold.usable) << cold.message;
    return planner.replan(cold.trajectory, 5.0, cold.trajectory.positionAt(5.0), theta);
  };
  const PlanResult own = replanned(options, true), fresh = replanned(options, false);
  ASSERT_TRUE(own.usable && fresh.usable) << own.message << " / " << fresh.message;
  EXPECT_TRUE(own.first_qp_from_last_plan);
  EXPECT_FALSE(fresh.first_qp_from_last_plan);
  EXPECT_LT(own.first_qp_iterations, fresh.first_qp_iterations);
  EXPECT_LT(own.ipopt_iterations, fresh.ipopt_iterations);
  EXPECT_LT(own.cost, own.seed_cost - 1e-4) << "the replan did not answer the correction";
  EXPECT_NEAR(own.cost, fresh.cost, 1e-3 * std::abs(fresh.cost));

  // Off, the planner that made the plan replans it as any other would.
  options.replan_qp_warm_start = false;
  const PlanResult own_off = replanned(options, true);
  EXPECT_FALSE(own_off.first_qp_from_last_plan);
  EXPECT_EQ(own_off.ipopt_iterations, fresh.ipopt_iterations);
  EXPECT_EQ(own_off.cost, fresh.cost);
}

TEST(Planner, TheSameTaskAtAnotherSpacingHasTheSameOptimum) {
  // Weighed as time integrals, the table term and the efficiency term keep their balance at any
  // number of waypoints: the hand's mean height over the plan stays put from N = 21 to 81
  // (within what the coarser piecewise-linear path can follow).
  const Task task = loadTask(test::defaultTask());
  const int table = task.featureSet().find("table");
  const auto meanHeight = [&](bool invariant, double spacing) {
    PlannerOptions options;
    options.spacing_invariant_cost = invariant;
    Planner planner(task, options);
    PlanRequest request = planner.defaultRequest();
    request.theta[table] = 0.3;
    request.spacing = spacing;
    const PlanResult result = planner.plan(request);
    EXPECT_TRUE(result.usable) << result.message;
    TrajectoryKinematics kinematics(*task.robot, task.frame);
    double sum = 0.0;
    const int samples = 200;
    for (int k = 0; k <= samples; ++k) {
      sum += kinematics.at(result.trajectory.positionAt(task.duration * k / samples), false).position.z();
    }
    return sum / (samples + 1);
  };
  const double coarse = meanHeight(true, 1.0), fine = meanHeight(true, 0.25);
  EXPECT_NEAR(coarse, fine, 0.025);
  // Summed per waypoint instead, the finer plan weighs the table 16 times as much against the
  // efficiency term (measured: 12 cm lower against 1.5 cm).
  const double coarse_summed = meanHeight(false, 1.0), fine_summed = meanHeight(false, 0.25);
  EXPECT_GT(std::abs(coarse_summed - fine_summed), 4.0 * std::abs(coarse - fine));
}

TEST(Planner, FullNlpModePlansTheSameTask) {
  const Task task = loadTask(test::defaultTask());
  PlannerOptions options;
  options.mode = PlannerMode::kNlp;
  Planner planner(task, options);
  PlanRequest request = planner.defaultRequest();
  request.duration = 10.0, request.spacing = 1.0;
  request.theta[task.featureSet().find("table")] = 0.3;
  const PlanResult result = planner.plan(request);
  ASSERT_TRUE(result.usable) << statusName(result.status) << ": " << result.message;
  EXPECT_EQ(result.subproblems, result.inits_tried);
}

/// phri_bench_planner's seed 8, problem 44: a cold plan that ends with the hand's two capsules
/// on the table inside the margin's buffer, where a replan's ℓ1 merit rejects every step the
/// post-check passes (docs/benchmarks.md, "A replan the merit cannot leave").
Task handOnTheTableTask() {
  Task task = loadTask(test::defaultTask());
  addBox(task, "box0", {0.091371675150295151, 0.086620173404524839, 0.10502476140819601},
         {-0.55463981259430151, 0.59960526190073871, 0.13270109619783926}, 0.94148574308978794);
  addBox(task, "box1", {0.037387956585007778, 0.094011964076048879, 0.1381105193155574},
         {-0.59333174514003817, -0.43292326756772326, -0.014226211436977373}, 2.1942592786895792);
  addBox(task, "box2", {0.08130860750123714, 0.093339123092645665, 0.079237855178345112},
         {-0.66550490361819947, -0.21956143144859797, -0.03062956941352582}, 1.1474938924430942);
  task.start = vec({4.566517780060372, 1.3908376509608678, 1.4622126384638803, 1.0934286931166564, 1.6282505126380951,
                    4.7421076274126861, 5.5290995655482087});
  task.goal_joints = vec({3.5509684555550738, 1.3018048016371591, 3.601879649393628, 4.0904436656507386,
                          3.5877380061759681, 1.9093059141229507, 4.7455951933071976});
  return task;
}

TEST(Planner, AReplanWhoseOptimisationEndsNoCheaperThanItsEarlyPlanReturnsTheEarlyPlan) {
  const Task task = handOnTheTableTask();
  const auto replanned = [&](double budget_ms, std::vector<PlanResult>& early) {
    PlannerOptions options;
    options.replan_budget_ms = budget_ms;
    return replanAfterACorrection(task, options, early);
  };
  std::vector<PlanResult> early, none;
  const PlanResult warm = replanned(1e-6, early);
  // Without a budget the same optimisation runs, with no early plan to fall back on.
  const PlanResult alone = replanned(0.0, none);
  ASSERT_EQ(early.size(), 1u);
  ASSERT_TRUE(none.empty());
  ASSERT_TRUE(warm.usable && alone.usable) << warm.message << " / " << alone.message;
  ASSERT_GE(alone.cost, early[0].cost) << "the optimisation now beats the early plan here: this scene no longer "
                                          "shows the case";
  EXPECT_TRUE(warm.early_returned) << warm.message;
  EXPECT_FALSE(alone.early_returned);
  EXPECT_EQ(warm.trajectory.waypoints, early[0].trajectory.waypoints);
  EXPECT_EQ(warm.cost, early[0].cost);
  EXPECT_TRUE(warm.check.passed);
  EXPECT_TRUE(std::isfinite(warm.max_violation)) << "the plan returned measures the early plan's violation";
  EXPECT_LT(warm.cost, warm.seed_cost) << "the replan did not answer the correction";
  EXPECT_NE(warm.message.find("the early plan"), std::string::npos) << warm.message;
}

/// The default task with a post across the straight path (phri_bench_planner's seed 11,
/// problem 128): planned from the straight line, link 3 ends inside the post.
Task postAcrossThePathTask() {
  Task task = loadTask(test::defaultTask());
  SceneObject post;
  post.name = "post";
  post.shape = SceneObject::Shape::kCylinder;
  post.collision = true;
  post.radius = 0.03;
  post.length = 0.94582649735750368;
  post.pose.translation() = Eigen::Vector3d(-0.35185431229794362, 0.07362002282344679, 0.37131324867875182);
  task.scene.objects.push_back(post);
  task.start = vec({2.4888011464561752, 1.1870235419328101, 3.0119142408000008, 3.9240590427271456,
                    5.1514141476408142, 3.1239343540928712, 5.9386853123095147});
  task.goal_joints = vec({4.6850661155784081, 2.1186370507038315, 3.9339124824721297, 5.7066632125427619,
                          3.8351483866573646, 1.9188768914571783, 4.5113245237948618});
  return task;
}

TEST(Planner, APostTheStraightLineRunsThroughIsPlannedAroundFromAFartherSeed) {
  const Task task = postAcrossThePathTask();
  const auto planned = [&](const PlannerOptions& options) {
    Planner planner(task, options);
    Eigen::VectorXd theta;
    return coldPlanBeforeACorrection(planner, task, theta);
  };
  PlannerOptions near_seeds;  // the seeds of before: three, mid-points within 0.6 rad
  near_seeds.num_inits = 3;
  near_seeds.init_perturbation = 0.6;
  const PlanResult near = planned(near_seeds);
  ASSERT_FALSE(near.usable) << "seeds near the straight line now plan this scene: it no longer shows the case";
  const PlanResult plan = planned(PlannerOptions());
  ASSERT_TRUE(plan.usable) << plan.message;
  EXPECT_GT(plan.inits_tried, 1) << "the straight line alone planned it";
  EXPECT_TRUE(plan.check.passed);
  EXPECT_GE(plan.min_clearance, PlannerOptions().self_margin);
}

TEST(Planner, APlanThatNeedsMoreSeedsReportsProgressAtEverySeedAndStepAndIsTheSamePlan) {
  // The planner service sends its HEARTBEAT from here while a plan takes seconds.
  const Task task = postAcrossThePathTask();
  Eigen::VectorXd theta;
  Planner silent(task);
  const PlanResult without = coldPlanBeforeACorrection(silent, task, theta);
  Planner reporting(task);
  int calls = 0;
  reporting.setProgress([&calls] { ++calls; });
  const PlanResult with = coldPlanBeforeACorrection(reporting, task, theta);
  ASSERT_TRUE(with.usable) << with.message;
  ASSERT_GT(with.inits_tried, 1) << "the straight line alone planned it: the scene no longer needs more seeds";
  EXPECT_GE(calls, with.inits_tried + with.iterations) << "a seed or an accepted step went by without progress";
  EXPECT_EQ(with.trajectory.waypoints, without.trajectory.waypoints) << "reporting progress changed the plan";
}

TEST(Planner, APostCheckOnMoreThreadsGivesTheSamePlansAndTheSameChecks) {
  // postcheck_threads only changes the time: a plan through a post (more seeds), its replan,
  // and the post-check of a path through the table, which fails at the same segment.
  const Task task = postAcrossThePathTask();
  const auto with_threads = [](int threads) {
    PlannerOptions options;
    options.postcheck_threads = threads;
    return options;
  };
  Planner one(task, with_threads(1)), three(task, with_threads(3));
  Eigen::VectorXd theta_one, theta_three;
  const PlanResult a = coldPlanBeforeACorrection(one, task, theta_one);
  const PlanResult b = coldPlanBeforeACorrection(three, task, theta_three);
  ASSERT_TRUE(a.usable) << a.message;
  EXPECT_EQ(a.inits_tried, b.inits_tried);
  EXPECT_EQ(a.ipopt_iterations, b.ipopt_iterations);
  EXPECT_EQ(a.trajectory.waypoints, b.trajectory.waypoints);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.check.configurations, b.check.configurations);
  EXPECT_EQ(a.check.scene_clearance, b.check.scene_clearance);
  EXPECT_EQ(a.check.self_clearance, b.check.self_clearance);
  const Eigen::VectorXd q_now = a.trajectory.waypoints.row(10).transpose();
  const PlanResult replan_one = one.replan(a.trajectory, a.trajectory.times[10], q_now, theta_one);
  const PlanResult replan_three = three.replan(b.trajectory, b.trajectory.times[10], q_now, theta_three);
  ASSERT_TRUE(replan_one.usable) << replan_one.message;
  EXPECT_EQ(replan_one.trajectory.waypoints, replan_three.trajectory.waypoints);

  test::TempDir dir;
  const Task low = loadTask(writeTask(dir, kLowA, "goal: " + list(kLowB)));
  Planner low_one(low, with_threads(1)), low_three(low, with_threads(3));
  const PostCheck fails_one = low_one.postCheck(low.straightLine().waypoints, low_one.defaultRequest());
  const PostCheck fails_three = low_three.postCheck(low.straightLine().waypoints, low_three.defaultRequest());
  ASSERT_FALSE(fails_one.passed);
  EXPECT_FALSE(fails_three.passed);
  EXPECT_EQ(fails_one.problem, fails_three.problem);
  EXPECT_EQ(fails_one.configurations, fails_three.configurations);
}

}  // namespace
}  // namespace phri
