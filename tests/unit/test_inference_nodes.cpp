// The β-estimator and θ-learner services' logic, in process, and their LCM conversions.
#include <gtest/gtest.h>

#include <filesystem>

#include <phri/bus/lcm_arm.hpp>
#include <phri/bus/lcm_inference.hpp>
#include <phri/config/inference_config.hpp>
#include <phri/inference/estimator_node.hpp>
#include <phri/inference/learner_node.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

struct Nodes {
  Task task = loadTask(test::defaultTask());
  InferenceConfig config = loadInferenceConfig(defaultInferenceConfigPath());
  BetaEstimatorNode estimator{BetaEstimator(task.featureSet().subset({"table", "cup"}),
                                            TrajectoryDeformation(task.deformation_window, task.deformation_mu),
                                            config.relevance, config.estimator)};
  TimedPlan plan() const {
    TimedPlan p;
    p.plan_id = 3;
    p.start_utime = 1'000'000;
    p.trajectory = task.straightLine();
    return p;
  }
};

InteractionEvent event(int64_t seq, int64_t utime, InteractionEvent::Phase phase, double scale, int64_t plan_id = 3) {
  InteractionEvent e;
  e.seq = seq;
  e.utime = utime;
  e.plan_id = plan_id;
  e.trajectory_time = 4.0 + 1e-6 * (utime - 5'000'000);
  e.u_h = scale * (Eigen::VectorXd(7) << 0.5, 6.0, -0.3, 5.0, -0.2, 1.0, -0.1).finished();
  e.q = Eigen::VectorXd::Zero(7);
  e.phase = phase;
  return e;
}

/// The estimate of one push on n.plan(): its start at 5 s, its end 10 ms later.
BetaReport onePush(Nodes& n) {
  if (auto refused = n.estimator.onPlan(n.plan())) throw std::runtime_error("plan refused: " + *refused);
  n.estimator.onInteraction(event(1, 5'000'000, InteractionEvent::Phase::kStart, 1.0));
  return n.estimator.onInteraction(event(1, 5'010'000, InteractionEvent::Phase::kEnd, 0.1)).report.value();
}

TEST(BetaEstimatorNode, OnePushGivesOneEstimateFromItsPeakSample) {
  Nodes n;
  ASSERT_FALSE(n.estimator.onPlan(n.plan()));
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
  ASSERT_FALSE(n.estimator.onPlan(n.plan()));
  using P = InteractionEvent::Phase;
  EXPECT_TRUE(n.estimator.onInteraction(event(1, 5'000'000, P::kStart, 1.0, 99)).dropped.value().find("unknown plan_id 99") !=
              std::string::npos);
  InteractionEvent nan = event(1, 5'000'000, P::kStart, 1.0);
  nan.u_h[3] = std::nan("");
  EXPECT_TRUE(n.estimator.onInteraction(nan).dropped);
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
  EXPECT_TRUE(n.estimator.onPlan(old));  // not newer than plan 3
}

TEST(BetaEstimatorNode, FollowsARestartedMonitorAndDropsEventsOffTheirPlansClock) {
  Nodes n;
  ASSERT_FALSE(n.estimator.onPlan(n.plan()));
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

TEST(ThetaLearnerNode, DropsEstimatesThatDoNotNameExactlyItsFeatures) {
  Nodes n;
  const BetaReport report = onePush(n);
  ThetaLearnerNode learner(ThetaLearner({"table", "cup"}, Eigen::VectorXd::Zero(2), n.config.learner), "");
  BetaReport partial = report;
  partial.estimate.features.pop_back();
  const auto dropped = learner.onEstimate(partial);
  ASSERT_TRUE(dropped.dropped);
  EXPECT_NE(dropped.dropped->find("the learner's are [cup, table]"), std::string::npos) << *dropped.dropped;
  BetaReport foreign = report;
  foreign.estimate.features[1].name = "no_such_feature";
  foreign.interaction_seq = 1'000'000;
  EXPECT_TRUE(learner.onEstimate(foreign).dropped);
  EXPECT_EQ(learner.state().interaction_seq, -1);  // nothing consumed: the genuine one still applies
  EXPECT_TRUE(learner.onEstimate(report).changed);
}

TEST(ThetaLearnerNode, AppliesEachEstimateOncePersistsAndResumes) {
  Nodes n;
  const BetaReport report = onePush(n);
  test::TempDir dir;
  const std::string state = dir.path("theta.json");
  ThetaLearnerNode learner(ThetaLearner({"table", "cup"}, Eigen::VectorXd::Zero(2), n.config.learner), state);
  EXPECT_FALSE(learner.resumed());
  const auto applied = learner.onEstimate(report);
  ASSERT_TRUE(applied.changed);
  EXPECT_EQ(applied.changed->seq, 1);
  EXPECT_GT(applied.changed->theta[0], 0.0);  // lowering the cup: θ_table grows
  EXPECT_TRUE(learner.onEstimate(report).dropped);  // the same interaction again

  ThetaLearnerNode restarted(ThetaLearner({"table", "cup"}, Eigen::VectorXd::Zero(2), n.config.learner), state);
  EXPECT_TRUE(restarted.resumed());
  EXPECT_EQ(restarted.state().seq, 1);
  EXPECT_EQ(restarted.state().theta, applied.changed->theta);
  EXPECT_TRUE(restarted.onEstimate(report).dropped);  // a restart does not learn twice
  EXPECT_THROW(ThetaLearnerNode(ThetaLearner({"cup"}, Eigen::VectorXd::Zero(1), n.config.learner), state), InputError);
  test::TempDir other;
  const std::string broken = other.file("theta.json", "{\"seq\": 1");
  EXPECT_THROW(ThetaLearnerNode(ThetaLearner({"table", "cup"}, Eigen::VectorXd::Zero(2), n.config.learner), broken), InputError);
}

TEST(ThetaLearnerNode, AdoptsANewerThetaFromTheBus) {
  Nodes n;
  ThetaLearnerNode learner(ThetaLearner({"table"}, Eigen::VectorXd::Zero(1), n.config.learner), "");
  ThetaState heard = learner.state();
  heard.seq = 7;
  heard.theta[0] = 0.4;
  EXPECT_TRUE(learner.adopt(heard));
  EXPECT_DOUBLE_EQ(learner.state().theta[0], 0.4);
  heard.seq = 5;
  EXPECT_FALSE(learner.adopt(heard));
  heard.seq = 9;
  heard.features = {"cup"};
  EXPECT_FALSE(learner.adopt(heard));
}

TEST(LcmInference, EstimatesAndThetaRoundTripAndBadMessagesAreRefused) {
  Nodes n;
  ASSERT_FALSE(n.estimator.onPlan(n.plan()));
  n.estimator.onInteraction(event(1, 5'000'000, InteractionEvent::Phase::kStart, 1.0));
  const BetaReport report = n.estimator.onInteraction(event(1, 5'010'000, InteractionEvent::Phase::kEnd, 0.1)).report.value();
  const BetaReport back = lcmio::fromLcm(lcmio::toLcm(report), "BETA_ESTIMATE");
  ASSERT_EQ(back.estimate.features.size(), 2u);
  EXPECT_EQ(back.estimate.features[1].name, "cup");
  EXPECT_EQ(back.estimate.features[0].beta, report.estimate.features[0].beta);
  EXPECT_EQ(back.estimate.features[0].status(), CorrectionStatus::kConverged);

  phri::beta_estimate_t bad = lcmio::toLcm(report);
  bad.num_features = 3;
  EXPECT_THROW(lcmio::fromLcm(bad, "BETA_ESTIMATE"), InputError);
  bad = lcmio::toLcm(report);
  bad.features[0].p_relevant = 1.5;
  EXPECT_THROW(lcmio::fromLcm(bad, "BETA_ESTIMATE"), InputError);
  bad = lcmio::toLcm(report);
  bad.features[1].delta_phi = std::nan("");
  EXPECT_THROW(lcmio::fromLcm(bad, "BETA_ESTIMATE"), InputError);
  bad = lcmio::toLcm(report);
  bad.features[0].status = 42;
  EXPECT_THROW(lcmio::fromLcm(bad, "BETA_ESTIMATE"), InputError);

  ThetaState state;
  state.seq = 4;
  state.features = {"table"};
  state.theta = Eigen::VectorXd::Constant(1, 0.25);
  EXPECT_EQ(lcmio::fromLcm(lcmio::toLcm(state), "THETA").theta, state.theta);
  phri::theta_t theta = lcmio::toLcm(state);
  theta.theta.push_back(1.0);
  EXPECT_THROW(lcmio::fromLcm(theta, "THETA"), InputError);
  theta = lcmio::toLcm(state);
  theta.method = "clever";
  EXPECT_THROW(lcmio::fromLcm(theta, "THETA"), InputError);

  phri::interaction_t interaction = lcmio::toLcm(event(1, 5'000'000, InteractionEvent::Phase::kStart, 1.0));
  EXPECT_EQ(lcmio::fromLcm(interaction, 7, "INTERACTION").u_h, event(1, 0, InteractionEvent::Phase::kStart, 1.0).u_h);
  interaction.phase = 9;
  EXPECT_THROW(lcmio::fromLcm(interaction, 7, "INTERACTION"), InputError);
  interaction = lcmio::toLcm(event(1, 5'000'000, InteractionEvent::Phase::kStart, 1.0));
  interaction.num_joints = 6;
  EXPECT_THROW(lcmio::fromLcm(interaction, 7, "INTERACTION"), InputError);
}

}  // namespace
}  // namespace phri
