// The β-estimator service's logic, in process.
#include <gtest/gtest.h>

#include <cmath>

#include <phri/inference/estimator_node.hpp>
#include <phri/util/error.hpp>
#include "inference_support.hpp"

namespace phri {
namespace {

using test::event;
using test::Nodes;

TEST(BetaEstimatorNode, OnePushGivesOneEstimateFromItsPeakSample) {
  Nodes n;
  ASSERT_FALSE(n.estimator.onPlan(n.plan()).ignored);
  using P = InteractionEvent::Phase;
  EXPECT_FALSE(n.estimator.onInteraction(event(1, 5'000'000, P::kStart, 0.3)).report);
  EXPECT_FALSE(n.estimator.onInteraction(event(1, 5'010'000, P::kOngoing, 1.0)).report);
  EXPECT_FALSE(n.estimator.onInteraction(event(1, 5'020'000, P::kOngoing, 0.6)).report);
  const auto end = n.estimator.onInteraction(event(1, 5'030'000, P::kEnd, 0.1));
  ASSERT_TRUE(end.report);
  EXPECT_EQ(end.report->utime, 5'010'000);  // the peak sample
  EXPECT_EQ(end.report->interaction_seq, 1);
  ASSERT_EQ(end.report->estimate.features.size(), 2u);
  const FeatureEstimate& table = end.report->estimate.features[0];
  EXPECT_EQ(table.name, "table");
  EXPECT_TRUE(table.usable());
  EXPECT_LT(table.delta_phi, 0.0);  // the demo push lowers the cup
  EXPECT_NEAR(end.report->estimate.u_h_norm2, event(1, 0, P::kStart, 1.0).u_h.squaredNorm(), 1e-12);
}

TEST(BetaEstimatorNode, BadEventsAreDroppedWithAReasonAndChangeNothing) {
  Nodes n;
  ASSERT_FALSE(n.estimator.onPlan(n.plan()).ignored);
  using P = InteractionEvent::Phase;
  EXPECT_TRUE(n.estimator.onInteraction(event(1, 5'000'000, P::kStart, 1.0, 99)).dropped.value().find("unknown plan_id 99") !=
              std::string::npos);
  InteractionEvent short_push = event(1, 5'000'000, P::kStart, 1.0);
  short_push.u_h.conservativeResize(6);
  EXPECT_TRUE(n.estimator.onInteraction(short_push).dropped);
  EXPECT_FALSE(n.estimator.onInteraction(event(1, 5'000'000, P::kStart, 1.0)).dropped);
  EXPECT_TRUE(n.estimator.onInteraction(event(1, 4'000'000, P::kOngoing, 5.0)).dropped.value().find("not after") !=
              std::string::npos);
  const auto end = n.estimator.onInteraction(event(1, 5'010'000, P::kEnd, 0.2));
  ASSERT_TRUE(end.report);
  EXPECT_EQ(end.report->utime, 5'000'000);  // the stale 5× sample did not become the peak
  EXPECT_TRUE(n.estimator.onInteraction(event(1, 5'020'000, P::kEnd, 0.2)).dropped);  // already estimated
  TimedPlan old = n.plan();
  old.plan_id = 2;
  EXPECT_TRUE(n.estimator.onPlan(old).ignored);  // not newer than plan 3
  // The planner's copy of its current plan, sent again every second, is no error.
  EXPECT_FALSE(n.estimator.onPlan(n.plan()).ignored);
}

TEST(BetaEstimatorNode, FollowsARestartedMonitorAndDropsEventsOffTheirPlansClock) {
  Nodes n;
  ASSERT_FALSE(n.estimator.onPlan(n.plan()).ignored);
  using P = InteractionEvent::Phase;
  n.estimator.onInteraction(event(1, 5'000'000, P::kStart, 1.0));
  ASSERT_TRUE(n.estimator.onInteraction(event(1, 5'010'000, P::kEnd, 0.1)).report);
  // The monitor restarted and counts from 1 again: a later push with the same seq is new.
  n.estimator.onInteraction(event(1, 8'000'000, P::kStart, 1.0));
  const auto again = n.estimator.onInteraction(event(1, 8'010'000, P::kEnd, 0.1));
  ASSERT_TRUE(again.report) << again.dropped.value_or("");
  EXPECT_EQ(again.report->utime, 8'000'000);
  // An hour ahead of where its own trajectory_time puts it on the plan.
  InteractionEvent future = event(2, 9'000'000, P::kStart, 1.0);
  future.utime += 3'600'000'000;
  const auto dropped = n.estimator.onInteraction(future);
  ASSERT_TRUE(dropped.dropped);
  EXPECT_NE(dropped.dropped->find("off its time on plan 3"), std::string::npos) << *dropped.dropped;
  n.estimator.onInteraction(event(2, 9'000'000, P::kStart, 1.0));  // the clock was not moved
  EXPECT_TRUE(n.estimator.onInteraction(event(2, 9'010'000, P::kEnd, 0.1)).report);
}

// Over a lossy network (phri-lcm-bridge): a duplicated event is handled once, so a push is
// estimated once; a push whose end event was lost is estimated from its peak when the next
// push begins, not forgotten.
TEST(BetaEstimatorNode, DuplicatesCountOnceAndAPushWithALostEndIsStillEstimated) {
  Nodes n;
  ASSERT_FALSE(n.estimator.onPlan(n.plan()).ignored);
  using P = InteractionEvent::Phase;
  int reports = 0;
  for (const auto& e : {event(1, 5'000'000, P::kStart, 0.5), event(1, 5'000'000, P::kStart, 0.5),
                        event(1, 5'010'000, P::kOngoing, 1.0), event(1, 5'020'000, P::kEnd, 0.1),
                        event(1, 5'020'000, P::kEnd, 0.1)}) {
    const auto r = n.estimator.onInteraction(e);
    reports += r.report.has_value() + r.recovered.has_value();
  }
  EXPECT_EQ(reports, 1);
  // Push 2 loses its end event; push 3 begins.
  n.estimator.onInteraction(event(2, 6'000'000, P::kStart, 0.4));
  n.estimator.onInteraction(event(2, 6'010'000, P::kOngoing, 0.9));
  const auto next = n.estimator.onInteraction(event(3, 7'000'000, P::kStart, 0.3));
  ASSERT_TRUE(next.recovered) << next.recovered_dropped.value_or("");
  EXPECT_FALSE(next.report);
  EXPECT_EQ(next.recovered->interaction_seq, 2);
  EXPECT_EQ(next.recovered->utime, 6'010'000);  // its peak
  const auto end3 = n.estimator.onInteraction(event(3, 7'010'000, P::kEnd, 0.1));
  ASSERT_TRUE(end3.report);
  EXPECT_EQ(end3.report->interaction_seq, 3);
  EXPECT_FALSE(end3.recovered);
  // Push 2's end arriving late (reordered) is not a second estimate.
  const auto late = n.estimator.onInteraction(event(2, 6'020'000, P::kEnd, 0.1));
  EXPECT_FALSE(late.report);
  EXPECT_FALSE(late.recovered);
}

// A restarted estimator knows no plan until the planner's copy of it comes (within a second):
// the push under way meanwhile is held, then estimated, not lost.
TEST(BetaEstimatorNode, ARestartedEstimatorHoldsAPushUntilItsPlanComesAndEstimatesItThen) {
  Nodes n;
  using P = InteractionEvent::Phase;
  EXPECT_TRUE(n.estimator.onInteraction(event(4, 5'000'000, P::kStart, 0.3)).held);
  EXPECT_TRUE(n.estimator.onInteraction(event(4, 5'010'000, P::kOngoing, 1.0)).held);
  const BetaEstimatorNode::PlanOutcome copy = n.estimator.onPlan(n.plan());
  EXPECT_FALSE(copy.ignored);
  EXPECT_FALSE(copy.held_dropped);
  ASSERT_EQ(copy.held_events.size(), 2u);
  for (const auto& r : copy.held_events) EXPECT_FALSE(r.report || r.dropped || r.held);
  const auto end = n.estimator.onInteraction(event(4, 5'020'000, P::kEnd, 0.1));
  ASSERT_TRUE(end.report) << end.dropped.value_or("");
  EXPECT_EQ(end.report->utime, 5'010'000);  // the peak was one of the held samples
  EXPECT_EQ(end.report->interaction_seq, 4);

  // A whole push before the plan: estimated as the plan arrives.
  Nodes m;
  for (const auto& e : {event(1, 5'000'000, P::kStart, 1.0), event(1, 5'010'000, P::kEnd, 0.1)}) {
    EXPECT_TRUE(m.estimator.onInteraction(e).held);
  }
  const auto late = m.estimator.onPlan(m.plan());
  ASSERT_EQ(late.held_events.size(), 2u);
  ASSERT_TRUE(late.held_events[1].report);
  EXPECT_EQ(late.held_events[1].report->utime, 5'000'000);
  EXPECT_FALSE(m.estimator.onInteraction(event(1, 5'010'000, P::kEnd, 0.1)).report);  // a copy of it: once
}

TEST(BetaEstimatorNode, HeldEventsOfAnotherPlanOrPastTheBoundAreLetGoWithAReason) {
  Nodes n;
  using P = InteractionEvent::Phase;
  EXPECT_TRUE(n.estimator.onInteraction(event(1, 5'000'000, P::kStart, 1.0, 2)).held);  // the plan before 3
  for (size_t k = 1; k < BetaEstimatorNode::kMaxHeldEvents; ++k) {
    ASSERT_TRUE(n.estimator.onInteraction(event(1, 5'000'000 + 10'000 * k, P::kOngoing, 0.5)).held);
  }
  const auto over = n.estimator.onInteraction(event(1, 20'000'000, P::kOngoing, 0.5));
  EXPECT_FALSE(over.held);
  ASSERT_TRUE(over.dropped);
  EXPECT_NE(over.dropped->find("no plan yet"), std::string::npos) << *over.dropped;
  const auto outcome = n.estimator.onPlan(n.plan());
  ASSERT_TRUE(outcome.held_dropped);
  EXPECT_NE(outcome.held_dropped->find("1 of the interaction events"), std::string::npos) << *outcome.held_dropped;
  EXPECT_EQ(outcome.held_events.size(), BetaEstimatorNode::kMaxHeldEvents - 1);
  // A task switch abandons what is held.
  Nodes m;
  EXPECT_TRUE(m.estimator.onInteraction(event(1, 5'000'000, P::kStart, 1.0)).held);
  TaskSwitch task;
  task.task_id = 1;
  task.utime = 5'500'000;
  m.estimator.onTask(task, m.task.featureSet());
  EXPECT_TRUE(m.estimator.onPlan(m.plan()).held_events.empty());
}

// An accepted feature: THETA names it, the node estimates it from the next push on, with its
// candidates; a name the task does not have changes nothing.
TEST(BetaEstimatorNode, FollowsTheLearnersHypothesisSpace) {
  Nodes n;
  n.estimator.estimator().setCandidates(n.task.featureSet());
  ASSERT_FALSE(n.estimator.onPlan(n.plan()).ignored);
  EXPECT_FALSE(n.estimator.followHypothesisSpace({"cup", "table"}, n.task.featureSet()));  // same set, other order
  EXPECT_THROW(n.estimator.followHypothesisSpace({"table", "cup", "wind"}, n.task.featureSet()), InputError);
  EXPECT_THROW(n.estimator.followHypothesisSpace({"table", "efficiency"}, n.task.featureSet()), InputError);
  EXPECT_EQ(n.estimator.estimator().featureNames().size(), 2u);
  ASSERT_TRUE(n.estimator.followHypothesisSpace({"table", "cup", "human"}, n.task.featureSet()));
  EXPECT_EQ(n.estimator.estimator().candidateNames(), (std::vector<std::string>{"laptop", "origin"}));
  using P = InteractionEvent::Phase;
  n.estimator.onInteraction(event(1, 5'000'000, P::kStart, 1.0));
  const auto end = n.estimator.onInteraction(event(1, 5'010'000, P::kEnd, 0.1));
  ASSERT_TRUE(end.report);  // the remembered plan was kept
  EXPECT_EQ(end.report->estimate.features.size(), 3u);
  EXPECT_EQ(end.report->estimate.candidates.size(), 2u);
}

// TASK: events from before it are stale, and the task's features are estimated from the next
// push on.
TEST(BetaEstimatorNode, ATaskAbandonsThePushInProgressAndTakesItsFeatures) {
  Nodes n;
  ASSERT_FALSE(n.estimator.onPlan(n.plan()).ignored);
  using P = InteractionEvent::Phase;
  n.estimator.onInteraction(event(1, 5'000'000, P::kStart, 1.0));
  TaskSwitch task;
  task.utime = 5'005'000;
  task.task_id = 7;
  task.goal_joints = n.task.start;
  task.known = {"cup"};
  task.initial_theta = Eigen::VectorXd::Zero(1);
  EXPECT_TRUE(n.estimator.onTask(task, n.task.featureSet()));
  EXPECT_FALSE(n.estimator.onTask(task, n.task.featureSet()));  // a copy
  EXPECT_EQ(n.estimator.estimator().featureNames(), std::vector<std::string>{"cup"});
  const auto stale = n.estimator.onInteraction(event(1, 5'004'000, P::kEnd, 0.1));
  EXPECT_TRUE(stale.dropped);
  n.estimator.onInteraction(event(2, 5'100'000, P::kStart, 1.0));
  const auto next = n.estimator.onInteraction(event(2, 5'110'000, P::kEnd, 0.1));
  ASSERT_TRUE(next.report) << next.dropped.value_or("");
  ASSERT_EQ(next.report->estimate.features.size(), 1u);
  EXPECT_EQ(next.report->estimate.features[0].name, "cup");
  task.task_id = 8;
  task.known = {"wind"};
  EXPECT_THROW(n.estimator.onTask(task, n.task.featureSet()), InputError);
}

}  // namespace
}  // namespace phri
