// The planner service's logic: first plan after the bias delay, warm replans on θ̂ changes that
// keep the tracked plan's head and its goal time and respect the velocity limits.
#include <gtest/gtest.h>

#include <phri/config/planner_options_file.hpp>
#include <phri/evaluation/arrival_detector.hpp>
#include <phri/planning/planner_node.hpp>
#include <cmath>
#include <filesystem>
#include <optional>
#include <vector>
#include <tuple>

#include "test_support.hpp"

namespace phri {
namespace {

ArmStatus statusAt(int64_t utime, const Eigen::VectorXd& q) {
  ArmStatus s;
  s.utime = utime;
  s.q = q;
  s.dq = Eigen::VectorXd::Zero(q.size());
  return s;
}

/// The arm tracking `plan` (a status of an arm that took the plan up).
ArmStatus trackingAt(int64_t utime, const Eigen::VectorXd& q, const TimedPlan& plan) {
  ArmStatus s = statusAt(utime, q);
  s.plan_id = plan.plan_id;
  s.mode = ArmMode::kTracking;
  return s;
}

/// The default task's planner options, efficiency only, planning at the first status.
PlannerNodeOptions efficientAtOnce(const Task& task) {
  PlannerNodeOptions options;
  options.planner = loadPlannerOptions(test::defaultTask());
  options.theta = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(task.features.size()));
  options.theta[0] = 1.0;  // efficiency
  options.start_delay = 0.0;
  return options;
}

/// A THETA of the learner with θ_table = `value`.
ThetaState tableTheta(int64_t seq, double value) {
  ThetaState theta;
  theta.seq = seq;
  theta.features = {"table"};
  theta.theta = Eigen::VectorXd::Constant(1, value);
  return theta;
}

void expectWithinVelocityLimits(const Trajectory& t, const RobotModel& robot) {
  for (int k = 1; k < t.numWaypoints(); ++k) {
    const double dt = t.times[k] - t.times[k - 1];
    ASSERT_GT(dt, 1e-3) << "a (near) zero-length segment at waypoint " << k;
    for (int j = 0; j < t.dof(); ++j) {
      const double v = std::abs(t.waypoints(k, j) - t.waypoints(k - 1, j)) / dt;
      EXPECT_LE(v, robot.movableJoint(j).limits.velocity * (1 + 1e-6)) << "segment " << k << " joint " << j;
    }
  }
}

TEST(PlannerNode, PlansAfterTheDelayAndReplansWarmOnThetaChanges) {
  const Task task = loadTask(test::defaultTask());
  PlannerNodeOptions options;
  options.planner = loadPlannerOptions(test::defaultTask());
  options.theta = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(task.features.size()));
  options.theta[0] = 1.0;  // efficiency
  options.start_delay = 1.0;
  options.replan_lookahead = 1.0;
  PlannerNode node(task, options);
  const int64_t t0 = 10'000'000;
  EXPECT_FALSE(node.onStatus(statusAt(t0, task.start)).plan);
  EXPECT_FALSE(node.onStatus(statusAt(t0 + 500'000, task.start)).plan);  // still measuring bias
  const auto first = node.onStatus(statusAt(t0 + 1'000'000, task.start));
  ASSERT_TRUE(first.plan) << (first.dropped ? *first.dropped : "");
  EXPECT_EQ(first.plan->start_utime, t0 + 1'000'000);
  EXPECT_DOUBLE_EQ(first.plan->trajectory.duration(), task.duration);
  EXPECT_TRUE(node.onStatus(statusAt(t0, task.start)).dropped);  // stale status

  // 3.3 s into the plan, θ_table rises: keep the plan's next second, then the new optimum.
  const int64_t now = first.plan->start_utime + 3'300'000;
  const Eigen::VectorXd q_now = first.plan->trajectory.positionAt(3.3);
  EXPECT_FALSE(node.onStatus(trackingAt(now, q_now, *first.plan)).result);  // a copy of the plan at most
  ThetaState learned;
  learned.seq = 1;
  learned.features = {"table"};
  learned.theta = Eigen::VectorXd::Constant(1, 1.0);
  const auto replan = node.onTheta(learned);
  ASSERT_TRUE(replan.plan) << (replan.dropped ? *replan.dropped : "");
  const Trajectory& joined = replan.plan->trajectory;
  EXPECT_GT(replan.plan->plan_id, first.plan->plan_id);
  EXPECT_EQ(replan.plan->start_utime, now);
  EXPECT_LT((joined.positionAt(0.0) - q_now).norm(), 1e-12);                       // starts where the arm is driven
  EXPECT_LT((joined.positionAt(1.0) - first.plan->trajectory.positionAt(4.3)).norm(), 1e-9);  // head kept
  EXPECT_NEAR(joined.times[joined.numWaypoints() - 1], task.duration - 3.3, 1e-9);  // same goal time
  EXPECT_LT((joined.waypoints.bottomRows(1).transpose() - *task.goal_joints).norm(), 1e-6);
  {
    SCOPED_TRACE("first replan");
    expectWithinVelocityLimits(joined, *task.robot);
  }
  EXPECT_FALSE(node.onTheta(learned).plan);  // a republish of the same θ̂

  // A second change plans from the joined plan: still the same goal time, still within limits.
  const int64_t later = now + 2'700'000;
  EXPECT_FALSE(node.onStatus(trackingAt(later, joined.positionAt(2.7), *replan.plan)).result);
  learned.seq = 2;
  learned.theta[0] = 0.5;
  const auto again = node.onTheta(learned);
  ASSERT_TRUE(again.plan) << (again.dropped ? *again.dropped : "");
  EXPECT_NEAR(again.plan->trajectory.times[again.plan->trajectory.numWaypoints() - 1], task.duration - 6.0, 1e-9);
  {
    SCOPED_TRACE("second replan");
    expectWithinVelocityLimits(again.plan->trajectory, *task.robot);
  }

  learned.seq = 3;
  learned.features = {"elbow"};
  EXPECT_TRUE(node.onTheta(learned).dropped);
}

TEST(PlannerNode, EachReplanStartsItsFirstQpFromTheLastQpOfThePlanTheArmTracks) {
  const Task task = loadTask(test::defaultTask());
  // Two corrections, the second on the plan the first gave; every plan's Ipopt iterations.
  const auto replans = [&](bool from_last_qp) {
    PlannerNodeOptions options = efficientAtOnce(task);
    options.planner.replan_budget_ms = 0.0;  // the converged plans alone, whatever the clock
    options.planner.replan_qp_warm_start = from_last_qp;
    PlannerNode node(task, options);
    std::vector<PlanResult> plans;
    const auto first = node.onStatus(statusAt(10'000'000, task.start));
    EXPECT_TRUE(first.plan && first.result);
    if (!first.plan) return plans;
    const TimedPlan* tracked = &*first.plan;
    std::optional<PlannerNode::Result> replan;
    double at = 3.3;
    for (const double table : {1.0, 0.5}) {
      const int64_t now = tracked->start_utime + std::llround(at * 1e6);
      node.onStatus(trackingAt(now, tracked->trajectory.positionAt(at), *tracked));
      replan = node.onTheta(tableTheta(static_cast<int64_t>(plans.size()) + 1, table));
      EXPECT_TRUE(replan->plan && replan->result) << (replan->dropped ? *replan->dropped : "");
      if (!replan->plan) return plans;
      plans.push_back(*replan->result);
      tracked = &*replan->plan;
      at = 2.7;
    }
    return plans;
  };
  const std::vector<PlanResult> warm = replans(true), cold = replans(false);
  ASSERT_EQ(warm.size(), 2u);
  ASSERT_EQ(cold.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    SCOPED_TRACE("replan " + std::to_string(k + 1));
    // The node's seed (the tracked plan resampled on the grid to its goal time) is the rest of
    // the planner's last plan, so the rows match; whether that saves iterations is the
    // planner's matter (Planner.AReplanOfItsOwnPlanStartsItsFirstQpFromThatPlansLastQp).
    EXPECT_TRUE(warm[k].first_qp_from_last_plan);
    EXPECT_FALSE(cold[k].first_qp_from_last_plan);
    EXPECT_LT(warm[k].cost, warm[k].seed_cost) << "the replan did not answer the correction";
    EXPECT_LT(cold[k].cost, cold[k].seed_cost) << "the replan did not answer the correction";
  }
}

TEST(PlannerNode, ABudgetedReplanSendsItsFirstGoodPlanAtOnceAndOnlyABetterOneAfter) {
  const Task task = loadTask(test::defaultTask());
  PlannerNodeOptions options = efficientAtOnce(task);
  options.planner.replan_budget_ms = 1e-6;  // hand out the first checked, cheaper step
  PlannerNode node(task, options);
  std::vector<PlannerNode::Result> sent;
  node.setEarlyPlanSink([&](const PlannerNode::Result& early) { sent.push_back(early); });
  const auto first = node.onStatus(statusAt(10'000'000, task.start));
  ASSERT_TRUE(first.plan);
  EXPECT_TRUE(sent.empty()) << "a cold plan has no budget";
  const int64_t now = first.plan->start_utime + 3'300'000;
  const Eigen::VectorXd q_now = first.plan->trajectory.positionAt(3.3);
  EXPECT_FALSE(node.onStatus(trackingAt(now, q_now, *first.plan)).result);  // a copy of the plan at most
  const auto replan = node.onTheta(tableTheta(1, 1.0));
  ASSERT_EQ(sent.size(), 1u);
  ASSERT_TRUE(sent[0].plan && sent[0].result);
  const TimedPlan& early = *sent[0].plan;
  EXPECT_EQ(sent[0].result->status, PlanStatus::kBudgetReached);
  EXPECT_LT(sent[0].result->cost, sent[0].result->seed_cost);
  EXPECT_GT(early.plan_id, first.plan->plan_id);
  EXPECT_LT((early.trajectory.positionAt(0.0) - q_now).norm(), 1e-12);
  EXPECT_LT((early.trajectory.positionAt(1.0) - first.plan->trajectory.positionAt(4.3)).norm(), 1e-9);  // head kept
  expectWithinVelocityLimits(early.trajectory, *task.robot);
  ASSERT_TRUE(replan.result);
  if (replan.plan) {
    // The converged plan follows only when it is cheaper, as a newer plan with the same head.
    EXPECT_LT(replan.result->cost, sent[0].result->cost);
    EXPECT_GT(replan.plan->plan_id, early.plan_id);
    EXPECT_LT((replan.plan->trajectory.positionAt(1.0) - early.trajectory.positionAt(1.0)).norm(), 1e-9);
    EXPECT_EQ(node.current()->plan_id, replan.plan->plan_id);
  } else if (replan.dropped) {
    // Cheaper, but it came too late to take over from the early plan (a slow machine: an
    // AddressSanitizer build met this): the early plan stays.
    EXPECT_LT(replan.result->cost, sent[0].result->cost);
    EXPECT_NE(replan.dropped->find("too late to replace the early one"), std::string::npos) << *replan.dropped;
    EXPECT_EQ(node.current()->plan_id, early.plan_id);
  } else {
    // The optimisation ended no cheaper: the planner's result is the early plan, and the log says so.
    EXPECT_EQ(replan.result->cost, sent[0].result->cost);
    EXPECT_TRUE(replan.result->early_returned);
    ASSERT_TRUE(replan.note);
    EXPECT_EQ(replan.note->rfind("kept the early plan", 0), 0u) << *replan.note;
    EXPECT_EQ(node.current()->plan_id, early.plan_id);
  }
}

TEST(PlannerNode, APlanForAHoldingArmKeepsItStillWhileThePlanIsOnItsWay) {
  const Task task = loadTask(test::defaultTask());
  PlannerNodeOptions options = efficientAtOnce(task);
  options.replan_lookahead = 1.0;
  PlannerNode node(task, options);
  const auto first = node.onStatus(statusAt(10'000'000, task.start));
  ASSERT_TRUE(first.plan);
  // The arm refused a plan or its watchdog fired: it holds 3.3 s into the plan.
  ArmStatus holding = statusAt(first.plan->start_utime + 3'300'000, first.plan->trajectory.positionAt(3.3));
  holding.mode = ArmMode::kHolding;
  holding.plan_id = first.plan->plan_id;
  const auto recovery = node.onStatus(holding);
  ASSERT_TRUE(recovery.plan) << (recovery.dropped ? *recovery.dropped : "");
  const Trajectory& t = recovery.plan->trajectory;
  EXPECT_EQ(recovery.plan->start_utime, holding.utime);
  for (const double at : {0.0, 0.5, 1.0}) {
    EXPECT_LT((t.positionAt(at) - holding.q).norm(), 1e-12) << "moved " << at << " s after the status";
  }
  EXPECT_GT((t.positionAt(2.0) - holding.q).norm(), 1e-6) << "never left";
  EXPECT_LT((t.waypoints.bottomRows(1).transpose() - *task.goal_joints).norm(), 1e-6);
  expectWithinVelocityLimits(t, *task.robot);
}

// A hold late in the task (an arm restarted 5 s before the goal) plans only the rest of it,
// at the pace of the plan it left, not the task's whole duration again.
TEST(PlannerNode, APlanForAHoldingArmTakesTheTimeTheTrackedPlanHadLeft) {
  const Task task = loadTask(test::defaultTask());
  PlannerNodeOptions options = efficientAtOnce(task);
  options.replan_lookahead = 1.0;
  for (const double held_at : {15.0, 10.0}) {
    PlannerNode node(task, options);
    const auto first = node.onStatus(statusAt(10'000'000, task.start));
    ASSERT_TRUE(first.plan);
    const Trajectory& tracked = first.plan->trajectory;
    const double end = tracked.times[tracked.numWaypoints() - 1];
    const int64_t held_utime = first.plan->start_utime + static_cast<int64_t>(held_at * 1e6);
    const int64_t midway = (first.plan->start_utime + held_utime) / 2;  // the arm's clock moves in steps under 10 s
    node.onStatus(trackingAt(midway, tracked.positionAt(held_at / 2), *first.plan));
    ArmStatus holding = statusAt(held_utime, tracked.positionAt(held_at));
    holding.mode = ArmMode::kHolding;
    holding.plan_id = first.plan->plan_id;
    const auto recovery = node.onStatus(holding);
    ASSERT_TRUE(recovery.plan) << (recovery.dropped ? *recovery.dropped : "");
    const Trajectory& t = recovery.plan->trajectory;
    const double rest = end - held_at, took = t.times[t.numWaypoints() - 1] - options.replan_lookahead;
    EXPECT_GE(took, rest - 1e-9) << "held " << held_at << " s in";
    EXPECT_LE(took, rest + task.waypoint_spacing + 1e-9) << "held " << held_at << " s in";
    EXPECT_LT((t.waypoints.bottomRows(1).transpose() - *task.goal_joints).norm(), 1e-6);
    expectWithinVelocityLimits(t, *task.robot);
  }
}

// A person can push the arm a little past a position limit (its driver then holds there): the
// plan from there starts at the nearest configuration inside the limits, which the driver
// takes (it is within max_start_deviation), instead of no plan for as long as the arm is out.
TEST(PlannerNode, AnArmPushedPastALimitGetsAPlanFromInsideTheLimits) {
  const Task task = loadTask(test::defaultTask());
  PlannerNode node(task, efficientAtOnce(task));
  const auto first = node.onStatus(statusAt(10'000'000, task.start));
  ASSERT_TRUE(first.plan);
  ArmStatus holding = statusAt(first.plan->start_utime + 3'300'000, first.plan->trajectory.positionAt(3.3));
  int joint = task.robot->dof() - 1;  // the wrist's: at its limits the arm is clear of the mount
  while (!task.robot->movableJoint(joint).limits.has_position_limits) --joint;
  const JointLimits& limits = task.robot->movableJoint(joint).limits;
  holding.q[joint] = limits.upper + 0.007;
  holding.mode = ArmMode::kHolding;
  holding.plan_id = first.plan->plan_id;
  const auto recovery = node.onStatus(holding);
  ASSERT_TRUE(recovery.plan) << (recovery.dropped ? *recovery.dropped : "");
  const Trajectory& t = recovery.plan->trajectory;
  EXPECT_DOUBLE_EQ(t.waypoints(0, joint), limits.upper);
  EXPECT_LE((t.waypoints.row(0).transpose() - holding.q).cwiseAbs().maxCoeff(), 0.007 + 1e-12);
  EXPECT_LE(t.waypoints.col(joint).maxCoeff(), limits.upper);
  EXPECT_LT((t.waypoints.bottomRows(1).transpose() - *task.goal_joints).norm(), 1e-6);
}

// The planner's state file: a plan saved is adopted by a restarted planner whose arm tracks it;
// an unusable file is moved aside (not a crash loop) and a failed write keeps the old file.
TEST(PlannerNode, StateFileFaultsNeverStopThePlanner) {
  const Task task = loadTask(test::defaultTask());
  PlannerNodeOptions options = efficientAtOnce(task);
  test::TempDir dir;
  options.state_file = dir.path("planner.json");
  const int64_t t0 = 10'000'000;
  std::optional<TimedPlan> first;
  {
    PlannerNode node(task, options);
    first = node.onStatus(statusAt(t0, task.start)).plan;
    ASSERT_TRUE(first);
  }
  const std::string good = test::readFile(options.state_file);
  ASSERT_FALSE(good.empty());
  {
    PlannerNode restarted(task, options);  // its arm tracks the saved plan: adopted, no new plan
    EXPECT_FALSE(restarted.stateProblem());
    ArmStatus tracking = statusAt(t0 + 2'000'000, first->trajectory.positionAt(2.0));
    tracking.plan_id = first->plan_id;
    const auto adopted = restarted.onStatus(tracking);
    EXPECT_FALSE(adopted.result);  // sent again for whoever missed it, not planned again
    if (adopted.plan) EXPECT_EQ(adopted.plan->plan_id, first->plan_id);
    ASSERT_TRUE(restarted.current());
    EXPECT_EQ(restarted.current()->plan_id, first->plan_id);
  }
  for (const auto& [what, text] : std::vector<std::pair<std::string, std::string>>{
           {"truncated", good.substr(0, good.size() / 3)},
           {"empty", ""},
           {"wrong schema", R"({"plan_id": 1, "start_utime": 2, "theta_seq": 0, "theta": [1], "trajectory": {}})"},
           {"another arm", R"({"plan_id": 1, "start_utime": 2, "theta_seq": 0, "theta": [1, 0, 0, 0],
                              "trajectory": {"times": [0, 1], "waypoints": [[0, 0], [1, 1]]}})"}}) {
    SCOPED_TRACE(what);
    std::ofstream(options.state_file, std::ios::trunc) << text;
    PlannerNode node(task, options);
    ASSERT_TRUE(node.stateProblem());
    const std::string aside = node.stateProblem()->substr(node.stateProblem()->find("moved to ") + 9);
    EXPECT_EQ(test::readFile(aside), text);
    EXPECT_NE(node.stateProblem()->find(options.state_file), std::string::npos) << *node.stateProblem();
    EXPECT_TRUE(node.onStatus(statusAt(t0, task.start)).plan);  // plans cold, and saves again
    EXPECT_NE(test::readFile(options.state_file), text);
  }
  // A full disk: the plan is published, the error reported, the previous file kept.
  PlannerNode node(task, options);
  ASSERT_TRUE(node.onStatus(statusAt(t0, task.start)).plan);
  const std::string before = test::readFile(options.state_file);
  std::filesystem::create_symlink("/dev/full", options.state_file + ".tmp");
  node.onStatus(trackingAt(t0 + 500'000, task.start, *node.current()));
  ThetaState learned;
  learned.seq = 1;
  learned.features = {"table"};
  learned.theta = Eigen::VectorXd::Constant(1, 1.0);
  const auto replan = node.onTheta(learned);
  ASSERT_TRUE(replan.plan) << (replan.dropped ? *replan.dropped : "");
  ASSERT_TRUE(replan.save_error);
  EXPECT_NE(replan.save_error->find("No space left on device"), std::string::npos) << *replan.save_error;
  EXPECT_EQ(test::readFile(options.state_file), before);
}

// A TRAJECTORY lost on the way: the arm keeps tracking the older plan, and the planner sends
// the current one again a second (of arm time) after it sent it — once a second, not per status.
TEST(PlannerNode, SendsAPlanAgainWhileTheArmStillTracksAnOlderOne) {
  const Task task = loadTask(test::defaultTask());
  PlannerNodeOptions options = efficientAtOnce(task);
  PlannerNode node(task, options);
  const int64_t t0 = 10'000'000;
  const auto first = node.onStatus(statusAt(t0, task.start));
  ASSERT_TRUE(first.plan);
  // The arm on plan `on` where its clock puts it at `utime`.
  auto tracking = [](int64_t utime, const TimedPlan& on) {
    return trackingAt(utime, on.trajectory.positionAt(1e-6 * static_cast<double>(utime - on.start_utime)), on);
  };
  EXPECT_FALSE(node.onStatus(tracking(t0 + 500'000, *first.plan)).plan);  // taken up
  const int64_t now = t0 + 2'000'000;
  node.onStatus(tracking(now, *first.plan));
  ThetaState learned;
  learned.seq = 1;
  learned.features = {"table"};
  learned.theta = Eigen::VectorXd::Constant(1, 1.0);
  const auto replan = node.onTheta(learned);
  ASSERT_TRUE(replan.plan);
  // The replan is lost: the arm reports the first plan still.
  EXPECT_FALSE(node.onStatus(tracking(now + 500'000, *first.plan)).plan);  // may be on its way
  const auto again = node.onStatus(tracking(now + 1'000'000, *first.plan));
  ASSERT_TRUE(again.plan);
  EXPECT_FALSE(again.result);  // not planned again: the same plan
  EXPECT_EQ(again.plan->plan_id, replan.plan->plan_id);
  EXPECT_EQ(again.plan->trajectory.waypoints, replan.plan->trajectory.waypoints);
  ASSERT_TRUE(again.note);
  EXPECT_NE(again.note->find("sent plan " + std::to_string(replan.plan->plan_id) + " again"), std::string::npos) << *again.note;
  EXPECT_FALSE(node.onStatus(tracking(now + 1'500'000, *first.plan)).plan);  // once a second
  EXPECT_TRUE(node.onStatus(tracking(now + 2'000'000, *first.plan)).plan);
  // Taken up: no more notes, and the copies go on once a second (the next test says why).
  const auto taken = node.onStatus(tracking(now + 3'500'000, *replan.plan));
  ASSERT_TRUE(taken.plan);
  EXPECT_FALSE(taken.note);
}

/// The default task's planner, efficiency only, after its first plan (made at t0 from the start).
class PlannerNodeAfterItsFirstPlan : public ::testing::Test {
 protected:
  static constexpr int64_t t0 = 10'000'000;
  const Task task = loadTask(test::defaultTask());
  PlannerNode node{task, efficientAtOnce(task)};
  const PlannerNode::Result first = node.onStatus(statusAt(t0, task.start));
};

// A driver restarted late in a plan comes back idle, tracking nothing, where it was: short of
// the goal. Once the plan has run out, sending it again would be refused as over, so the
// planner plans the rest of the task from there (the soak's kill -9 of the simulator 10 ms
// before a plan's end left the arm there for the rest of the task).
TEST_F(PlannerNodeAfterItsFirstPlan, AnArmIdleShortOfTheGoalAfterThePlanRanOutGetsTheRestOfTheTask) {
  ASSERT_TRUE(first.plan);
  const Trajectory& plan = first.plan->trajectory;
  const double end = plan.duration();
  const auto at = [&](double t) { return first.plan->start_utime + std::llround(t * 1e6); };
  // Statuses every 0.1 s (the planner follows its arm's clock step by step): tracking the
  // plan until the driver is killed 1 s before its end, then idle where it was, tracking nothing.
  for (double t = 0.1; t < end - 1.0; t += 0.1) node.onStatus(trackingAt(at(t), plan.positionAt(t), *first.plan));
  const Eigen::VectorXd stranded = plan.positionAt(end - 1.0);
  ASSERT_GT((stranded - *task.goal_joints).cwiseAbs().maxCoeff(), ArrivalCriteria{}.position_tolerance);
  std::vector<std::pair<double, PlannerNode::Result>> answers;
  const auto idleUntil = [&](double from, double until) {
    for (double t = from; t < until; t += 0.1) {
      auto answer = node.onStatus(statusAt(at(t), stranded));
      if (answer.plan) answers.emplace_back(t, std::move(answer));
    }
  };
  idleUntil(end - 0.9, end);
  // Still moving just after the plan's end, it is left alone: an arm that has just finished a
  // plan settles onto its end for a moment.
  ArmStatus settling = statusAt(at(end + 0.02), stranded);
  settling.dq.setConstant(0.1);
  EXPECT_FALSE(node.onStatus(settling).plan);
  idleUntil(end + 0.1, end + 1.5);
  // Before the plan's end it is the lost plan, sent again; after it, the rest of the task from
  // where the arm is; a second later, that plan, sent again as the arm (here) never took it up.
  ASSERT_EQ(answers.size(), 3u);
  const auto& [t_resent, resent] = answers[0];
  EXPECT_LT(t_resent, end);
  EXPECT_FALSE(resent.result);
  EXPECT_EQ(resent.plan->plan_id, first.plan->plan_id);
  const auto& [t_rest, rest] = answers[1];
  EXPECT_GT(t_rest, end);
  ASSERT_TRUE(rest.result && rest.note);
  EXPECT_NE(rest.note->find("idle short of the goal"), std::string::npos) << *rest.note;
  EXPECT_LT((rest.plan->trajectory.positionAt(0.0) - stranded).norm(), 1e-9);
  EXPECT_LT((rest.plan->trajectory.waypoints.bottomRows(1).transpose() - *task.goal_joints).norm(), 1e-6);
  EXPECT_FALSE(answers[2].second.result);
  EXPECT_EQ(answers[2].second.plan->plan_id, rest.plan->plan_id);
}

// A subscriber that starts after a plan went out — a β-estimator restarted mid-task — cannot
// place a push on a plan it never saw, and the next plan only comes after a learned push. So
// the planner sends the plan the arm tracks again once a second (of arm time), without a note.
TEST_F(PlannerNodeAfterItsFirstPlan, SendsThePlanTheArmTracksAgainOnceASecondForSubscribersThatStartedSince) {
  ASSERT_TRUE(first.plan);
  const auto tracking = [&](int64_t utime) {
    return trackingAt(utime, first.plan->trajectory.positionAt(1e-6 * static_cast<double>(utime - first.plan->start_utime)),
                      *first.plan);
  };
  EXPECT_FALSE(node.onStatus(tracking(t0 + 500'000)).plan);
  const auto copy = node.onStatus(tracking(t0 + 1'000'000));
  ASSERT_TRUE(copy.plan);
  EXPECT_FALSE(copy.result);  // not planned again
  EXPECT_FALSE(copy.note);    // nothing to report: the arm has it
  EXPECT_EQ(copy.plan->plan_id, first.plan->plan_id);
  EXPECT_EQ(copy.plan->trajectory.waypoints, first.plan->trajectory.waypoints);
  EXPECT_FALSE(node.onStatus(tracking(t0 + 1'500'000)).plan);
  EXPECT_TRUE(node.onStatus(tracking(t0 + 2'000'000)).plan);
  // An arm stopped by an e-stop gets no copies: resuming is the operator's decision.
  ArmStatus stopped = tracking(t0 + 4'000'000);
  stopped.mode = ArmMode::kEstop;
  EXPECT_FALSE(node.onStatus(stopped).plan);
}

// A lost THETA: the learner republishes θ̂ every republish_period (1 s), so the planner hears
// the same θ̂ a second later and replans then; a lost change followed by a newer one is made up
// by the newer one (θ̂ is a state, not a delta: nothing has to be replayed).
TEST(PlannerNode, ALostThetaIsMadeUpByTheNextOneHeard) {
  const Task task = loadTask(test::defaultTask());
  PlannerNodeOptions options = efficientAtOnce(task);
  PlannerNode node(task, options);
  const int64_t t0 = 10'000'000;
  const auto first = node.onStatus(statusAt(t0, task.start));
  ASSERT_TRUE(first.plan);
  node.onStatus(trackingAt(t0 + 2'000'000, first.plan->trajectory.positionAt(2.0), *first.plan));
  // θ̂ seq 1 was lost on the way; seq 2 (a later push) arrives: planned for seq 2's θ̂.
  ThetaState later;
  later.seq = 2;
  later.features = {"table"};
  later.theta = Eigen::VectorXd::Constant(1, 0.8);
  const auto replan = node.onTheta(later);
  ASSERT_TRUE(replan.plan) << replan.dropped.value_or("");
  EXPECT_EQ(node.lastThetaSeq(), 2);
  EXPECT_EQ(node.theta()[task.findFeature("table")], 0.8);
  EXPECT_FALSE(node.onTheta(later).plan);  // its republish: nothing new
  // seq 1 arriving late (reordered) is older than what the plan is for: ignored.
  ThetaState stale = later;
  stale.seq = 1;
  stale.theta[0] = 0.3;
  EXPECT_FALSE(node.onTheta(stale).plan);
  EXPECT_EQ(node.theta()[task.findFeature("table")], 0.8);
}

}  // namespace
}  // namespace phri

namespace phri {
namespace {

/// The way back: from the default task's goal to its start, learning the table from 0.5.
TaskSwitch wayBack(const Task& task, int64_t utime) {
  TaskSwitch back;
  back.utime = utime;
  back.task_id = utime;
  back.name = "way back";
  back.goal_joints = task.start;
  back.duration = 10.0;
  back.waypoint_spacing = 0.5;
  back.known = {"table"};
  back.initial_theta = Eigen::VectorXd::Constant(1, 0.5);
  return back;
}

// TASK mid-run: the next plan goes from the arm's state to the new goal in the new time, with
// θ reset; a copy changes nothing, the old task's THETA is dropped, a restart keeps the task.
TEST(PlannerNode, TaskSwitchPlansToTheNewGoalAndSurvivesARestart) {
  const Task task = loadTask(test::defaultTask());
  PlannerNodeOptions options = efficientAtOnce(task);
  test::TempDir dir;
  options.state_file = dir.path("planner.json");
  const int64_t t0 = 10'000'000;
  PlannerNode node(task, options);
  const auto first = node.onStatus(statusAt(t0, task.start));
  ASSERT_TRUE(first.plan);
  ThetaState learned;
  learned.utime = t0 + 1'000'000;
  learned.seq = 4;
  learned.features = {"table"};
  learned.theta = Eigen::VectorXd::Constant(1, 2.0);
  const int64_t now = t0 + 3'000'000;
  const Eigen::VectorXd q_now = first.plan->trajectory.positionAt(3.0);
  node.onStatus(trackingAt(now, q_now, *first.plan));
  ASSERT_TRUE(node.onTheta(learned).plan);
  const int table = task.findFeature("table");

  const TaskSwitch back = wayBack(task, now + 10'000);
  node.onStatus(trackingAt(now + 10'000, first.plan->trajectory.positionAt(3.01), *first.plan));
  const auto switched = node.onTask(back);
  ASSERT_TRUE(switched.plan) << (switched.dropped ? *switched.dropped : "");
  ASSERT_TRUE(switched.note);
  const Trajectory& t = switched.plan->trajectory;
  EXPECT_LT((t.positionAt(0.0) - first.plan->trajectory.positionAt(3.01)).norm(), 1e-9);  // from the arm's state
  EXPECT_LT((t.waypoints.bottomRows(1).transpose() - task.start).norm(), 1e-6);            // to the new goal
  EXPECT_NEAR(t.duration(), back.duration, 1e-9);
  EXPECT_DOUBLE_EQ(node.theta()[table], 0.5);  // the task's initial weight, not the learned 2.0
  EXPECT_DOUBLE_EQ(node.theta()[0], 1.0);      // efficiency as configured
  expectWithinVelocityLimits(t, *task.robot);

  EXPECT_FALSE(node.onTask(back).plan);  // a copy
  learned.seq = 5;                        // the old task's learner, before it heard TASK
  EXPECT_TRUE(node.onTheta(learned).dropped);
  learned.utime = back.utime;             // the learner's reset θ̂ for the new task
  learned.seq = 6;
  learned.theta[0] = 0.5;
  const auto same = node.onTheta(learned);
  EXPECT_FALSE(same.plan);  // the same weights: nothing to replan
  EXPECT_FALSE(same.dropped);

  PlannerNode restarted(task, options);
  EXPECT_FALSE(restarted.stateProblem());
  ASSERT_TRUE(restarted.activeTask());
  EXPECT_EQ(restarted.activeTask()->task_id, back.task_id);
  ASSERT_TRUE(restarted.task().goal_joints);
  EXPECT_LT((*restarted.task().goal_joints - task.start).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(restarted.theta()[table], 0.5);
}

TEST(PlannerNode, ReportsProgressDuringEveryPlanAlsoAfterATaskSwitch) {
  // The service's HEARTBEAT rides on it: a switched task's planner must report too.
  const Task task = loadTask(test::defaultTask());
  PlannerNode node(task, efficientAtOnce(task));
  int calls = 0;
  node.setProgress([&calls] { ++calls; });
  const int64_t t0 = 10'000'000;
  const auto first = node.onStatus(statusAt(t0, task.start));
  ASSERT_TRUE(first.plan);
  EXPECT_GT(calls, 0) << "the first plan";
  const int64_t now = t0 + 3'000'000;
  node.onStatus(trackingAt(now, first.plan->trajectory.positionAt(3.0), *first.plan));
  int before = calls;
  ASSERT_TRUE(node.onTheta(tableTheta(1, 2.0)).plan);
  EXPECT_GT(calls, before) << "a replan";
  before = calls;
  ASSERT_TRUE(node.onTask(wayBack(task, now + 10'000)).plan);
  EXPECT_GT(calls, before) << "the switched task's first plan";
}

TEST(PlannerNode, BadTasksAreDroppedAndChangeNothing) {
  const Task task = loadTask(test::defaultTask());
  PlannerNode node(task, efficientAtOnce(task));
  ASSERT_TRUE(node.onStatus(statusAt(10'000'000, task.start)).plan);
  const int64_t first_plan = node.current()->plan_id;
  TaskSwitch wrong_size = wayBack(task, 10'010'000);
  wrong_size.goal_joints = Eigen::VectorXd::Zero(6);
  TaskSwitch unknown_feature = wayBack(task, 10'020'000);
  unknown_feature.known = {"elbow"};
  TaskSwitch nan_goal = wayBack(task, 10'030'000);
  (*nan_goal.goal_joints)[2] = std::nan("");
  for (const auto& [what, bad, expected] : std::vector<std::tuple<std::string, TaskSwitch, std::string>>{
           {"wrong joint count", wrong_size, "goal has 6 joints, the arm 7"},
           {"unknown feature", unknown_feature, "feature 'elbow'"},
           {"NaN goal", nan_goal, "not finite"}}) {
    SCOPED_TRACE(what);
    const auto result = node.onTask(bad);
    ASSERT_TRUE(result.dropped);
    EXPECT_NE(result.dropped->find(expected), std::string::npos) << *result.dropped;
    EXPECT_FALSE(result.plan);
    EXPECT_FALSE(node.activeTask());
    EXPECT_EQ(node.current()->plan_id, first_plan);
  }
}

}  // namespace
}  // namespace phri
