// The θ-learner: which features it learns, and from which relevance (per push or sequential).
#include <gtest/gtest.h>

#include <algorithm>

#include <phri/inference/beta_estimator.hpp>
#include <phri/inference/theta_learner.hpp>
#include <phri/inference/theta_update.hpp>
#include "inference_support.hpp"

namespace phri {
namespace {

using test::Fixture;
using test::kGoalA;
using test::push;
using test::report;
using test::sequentialConfig;

TEST(ThetaLearner, EfficiencyIsNeverLearnedAndUnusableEstimatesChangeNothing) {
  Fixture fx;
  BetaEstimator estimator(fx.features, fx.deformation, fx.config.relevance, fx.config.estimator);
  EXPECT_EQ(std::count(estimator.featureNames().begin(), estimator.featureNames().end(), "efficiency"), 0);
  ThetaLearner learner(estimator.featureNames(), Eigen::VectorXd::Zero(estimator.featureNames().size()),
                       fx.config.learner);
  const ThetaUpdate late = learner.update(estimator.estimate(fx.plan, 19.0, push({3, 3, 3, 3, 3, 3, 3})));
  EXPECT_FALSE(late.changed());
  const ThetaUpdate pushed = learner.update(estimator.estimate(fx.plan, 4.0, push({3, -3, 3, 3, 3, 3, 3})));
  EXPECT_TRUE(pushed.changed());
}

TEST(ThetaLearnerRelevance, SequentialModeLearnsFromThePosteriorPerPushModeFromThePush) {
  LearnerConfig config = sequentialConfig();
  ThetaLearner sequential({"table"}, Eigen::VectorXd::Zero(1), config);
  config.relevance.mode = RelevanceMode::kPerPush;
  ThetaLearner per_push({"table"}, Eigen::VectorXd::Zero(1), config);
  for (double llr : {2.0, 2.0}) {
    const PushEstimate e = report(1, llr, kGoalA).estimate;
    const ThetaUpdate s = sequential.update(e), p = per_push.update(e);
    EXPECT_EQ(s.p_relevant[0], e.features[0].p_relevant);
    EXPECT_EQ(p.p_sequential[0], s.p_sequential[0]);  // the filter runs in both modes
    const ThetaStep expect_s = adaptiveUpdate(s.before[0], -0.05, s.p_sequential[0], config.gains.at("table"));
    const ThetaStep expect_p = adaptiveUpdate(p.before[0], -0.05, e.features[0].p_relevant, config.gains.at("table"));
    EXPECT_EQ(s.after[0], expect_s.theta);
    EXPECT_EQ(p.after[0], expect_p.theta);
  }
  EXPECT_GT(sequential.theta()[0], per_push.theta()[0]);  // the second push is more certainly relevant
}

}  // namespace
}  // namespace phri
