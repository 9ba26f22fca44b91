// The LCM conversions of β̂ estimates, θ̂ and interactions.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <phri/bus/lcm_arm.hpp>
#include <phri/bus/lcm_inference.hpp>
#include <phri/inference/learner_node.hpp>
#include <phri/util/error.hpp>
#include "inference_support.hpp"

namespace phri {
namespace {

using test::event;
using test::kGoalA;
using test::Nodes;
using test::report;
using test::sequentialConfig;

TEST(LcmInference, EstimatesAndThetaRoundTripAndBadMessagesAreRefused) {
  Nodes n;
  ASSERT_FALSE(n.estimator.onPlan(n.plan()).ignored);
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

// Candidates travel with the estimate (the learner's misspecification monitor needs them), and
// are checked like the known features.
TEST(LcmInference, CandidatesRoundTripAndBadOnesAreRefused) {
  BetaReport report = test::report(10, 1.2, kGoalA);
  FeatureEstimate candidate;
  candidate.name = "human";
  candidate.delta_phi = 0.03;
  candidate.u_star_norm2 = 12.5;
  candidate.correction.status = CorrectionStatus::kConverged;
  report.estimate.candidates = {candidate};
  const BetaReport back = lcmio::fromLcm(lcmio::toLcm(report), "BETA_ESTIMATE");
  ASSERT_EQ(back.estimate.candidates.size(), 1u);
  EXPECT_EQ(back.estimate.candidates[0].name, "human");
  EXPECT_EQ(back.estimate.candidates[0].u_star_norm2, 12.5);
  EXPECT_TRUE(back.estimate.candidates[0].usable());

  phri::beta_estimate_t bad = lcmio::toLcm(report);
  bad.num_candidates = 2;
  EXPECT_NE(test::errorOf([&] { lcmio::fromLcm(bad, "BETA_ESTIMATE"); }).find("num_candidates"), std::string::npos);
  bad = lcmio::toLcm(report);
  bad.candidates[0].u_star_norm2 = -1.0;
  EXPECT_NE(test::errorOf([&] { lcmio::fromLcm(bad, "BETA_ESTIMATE"); }).find("'human'"), std::string::npos);
  bad = lcmio::toLcm(report);
  bad.candidates[0].name.clear();
  EXPECT_THROW(lcmio::fromLcm(bad, "BETA_ESTIMATE"), InputError);

  MisspecificationVerdict verdict;
  verdict.alarm = true;
  verdict.suggestion = "human";
  verdict.candidate_evidence = {{"human", 0.8}, {"table", 0.1}};
  verdict.known_evidence = {{"cup", 0.05}};
  verdict.chance = {{"human", 0.27}, {"table", 0.14}, {"cup", 0.047}};
  const phri::misspecification_t msg = lcmio::toLcm(verdict, 10, 3);
  EXPECT_TRUE(msg.alarm);
  EXPECT_EQ(msg.num_candidates, 2);
  EXPECT_EQ(msg.candidate_names, (std::vector<std::string>{"human", "table"}));
  EXPECT_EQ(msg.candidate_evidence, (std::vector<double>{0.8, 0.1}));
  EXPECT_EQ(msg.candidate_chance, (std::vector<double>{0.27, 0.14}));
  EXPECT_EQ(msg.num_known, 1);
  EXPECT_EQ(msg.known_chance, (std::vector<double>{0.047}));
  EXPECT_EQ(msg.interaction_seq, 3);
  const MisspecificationReport heard = lcmio::fromLcm(msg, "MISSPECIFICATION");
  EXPECT_EQ(heard.verdict.chance, verdict.chance);
  EXPECT_EQ(heard.verdict.candidate_evidence, verdict.candidate_evidence);
}

TEST(ThetaLearnerRelevance, ThetaAndEstimatesCarryBothNumbersThroughLcm) {
  ThetaLearnerNode node(ThetaLearner({"table"}, Eigen::VectorXd::Zero(1), sequentialConfig()), "");
  const BetaReport r = report(10, 1.2, kGoalA);
  node.onEstimate(r);
  const ThetaState back = lcmio::fromLcm(lcmio::toLcm(node.state()), "THETA");
  EXPECT_EQ(back.p_relevant, node.state().p_relevant);
  EXPECT_EQ(back.p_sequential, node.state().p_sequential);
  EXPECT_EQ(back.relevance_mode, RelevanceMode::kSequential);
  phri::theta_t bad = lcmio::toLcm(node.state());
  bad.p_sequential[0] = 1.0;
  EXPECT_THROW(lcmio::fromLcm(bad, "THETA"), InputError);
  bad = lcmio::toLcm(node.state());
  bad.p_relevant.push_back(0.5);
  EXPECT_THROW(lcmio::fromLcm(bad, "THETA"), InputError);
  bad = lcmio::toLcm(node.state());
  bad.relevance_mode = "psychic";
  EXPECT_THROW(lcmio::fromLcm(bad, "THETA"), InputError);

  const BetaReport estimate = lcmio::fromLcm(lcmio::toLcm(r), "BETA_ESTIMATE");
  EXPECT_EQ(estimate.estimate.goal, kGoalA);
  EXPECT_EQ(estimate.estimate.features[0].log_likelihood_ratio, 1.2);
  phri::beta_estimate_t wrong = lcmio::toLcm(r);
  wrong.features[0].log_likelihood_ratio = std::numeric_limits<double>::infinity();
  EXPECT_THROW(lcmio::fromLcm(wrong, "BETA_ESTIMATE"), InputError);
  wrong = lcmio::toLcm(r);
  wrong.num_joints = 3;
  EXPECT_THROW(lcmio::fromLcm(wrong, "BETA_ESTIMATE"), InputError);
}

}  // namespace
}  // namespace phri
