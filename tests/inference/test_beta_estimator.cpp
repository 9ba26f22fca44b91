// The β-estimator: u*, β̂ and P(relevant) of every known feature for one push.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include <phri/inference/beta_estimator.hpp>
#include <phri/inference/windowed_feature.hpp>
#include <phri/util/error.hpp>
#include "inference_support.hpp"

namespace phri {
namespace {

using test::Fixture;
using test::push;

TEST(OptimalCorrection, DegenerateCasesAreExplicitOutcomes) {
  Fixture fx;
  BetaEstimator estimator(fx.features, fx.deformation, fx.config.relevance, fx.config.estimator);
  const PushEstimate none = estimator.estimate(fx.plan, 4.0, Eigen::VectorXd::Zero(7));
  for (const auto& f : none.features) EXPECT_EQ(f.status(), CorrectionStatus::kNoPush) << f.name;
  // The straight line stays far from the laptop: pushing does not change that feature.
  const PushEstimate pushed = estimator.estimate(fx.plan, 4.0, push({1, 1, 1, 1, 1, 1, 1}));
  for (const auto& f : pushed.features) {
    if (f.name == "laptop") {
      EXPECT_EQ(f.delta_phi, 0.0);
      EXPECT_EQ(f.status(), CorrectionStatus::kNoFeatureChange);
      EXPECT_EQ(f.p_relevant, 0.0);
    } else {
      EXPECT_EQ(f.status(), CorrectionStatus::kConverged) << f.name;
    }
  }
  // Fewer than n waypoints left: no deformation, nothing to learn.
  const PushEstimate late = estimator.estimate(fx.plan, 19.0, push({1, 1, 1, 1, 1, 1, 1}));
  EXPECT_FALSE(late.window_start);
  for (const auto& f : late.features) EXPECT_FALSE(f.usable());
  // u_H was validated where it entered (message, file, command line): here a bad one is a bug.
  EXPECT_THROW(estimator.estimate(fx.plan, 4.0, push({1, 2, 3})), PreconditionError);
  EXPECT_THROW(estimator.estimate(fx.plan, 4.0, push({1, 2, 3, 4, 5, 6, std::nan("")})), PreconditionError);
  EXPECT_THROW(estimator.estimateWithWindow(fx.plan, 38, push({1, 1, 1, 1, 1, 1, 1})), InputError);
}

TEST(BetaEstimator, PushOnAnUnknownFeatureGivesLowBetaForEveryKnownOne) {
  Fixture fx;
  const FeatureSet known = fx.features.subset({"table", "cup"});
  BetaEstimator estimator(known, fx.deformation, fx.config.relevance, fx.config.estimator);
  // Gradients with respect to u of the two known features and of the unknown human feature.
  const int start = 9;
  Eigen::MatrixXd known_gradients(7, 2);
  Eigen::VectorXd human_gradient;
  FeatureSet all = fx.features;
  for (int i = 0; i < 2; ++i) {
    WindowedFeature w(known.feature(i), all.kinematics(), fx.plan.waypoints, start, fx.deformation);
    Eigen::VectorXd g;
    w.value(Eigen::VectorXd::Zero(7), g);
    known_gradients.col(i) = g;
  }
  WindowedFeature human(fx.features.feature(fx.features.find("human")), all.kinematics(), fx.plan.waypoints, start,
                        fx.deformation);
  human.value(Eigen::VectorXd::Zero(7), human_gradient);
  // Push along the human gradient with the known features' directions projected out.
  const Eigen::MatrixXd q = known_gradients.householderQr().householderQ() * Eigen::MatrixXd::Identity(7, 2);
  Eigen::VectorXd u_h = human_gradient - q * (q.transpose() * human_gradient);
  u_h *= 6.0 / u_h.norm();
  const PushEstimate irrelevant = estimator.estimateWithWindow(fx.plan, start, u_h);
  for (const auto& f : irrelevant.features) {
    ASSERT_TRUE(f.usable()) << f.name;
    EXPECT_LT(f.beta, 0.01) << f.name;
    EXPECT_LT(f.p_relevant, 0.2) << f.name;
  }
  // The same effort straight along the table gradient is a relevant, efficient push. (The
  // shipped fits, made on real pushes, never give the table more than P ≈ 0.66.)
  const Eigen::VectorXd along_table = known_gradients.col(0).normalized() * -6.0;
  const PushEstimate relevant = estimator.estimateWithWindow(fx.plan, start, along_table);
  EXPECT_GT(relevant.features[0].beta, 1.0);
  EXPECT_GT(relevant.features[0].p_relevant, 0.5);
  EXPECT_GT(relevant.features[0].p_relevant, irrelevant.features[0].p_relevant + 0.4);
}

TEST(BetaEstimator, APushAnotherFeatureExplainsBetterIsLessLikelyRelevantWithRivals) {
  Fixture fx;
  ASSERT_TRUE(fx.config.relevance.usesRivals()) << "the shipped relevance model has rival fits";
  RelevanceModel without = fx.config.relevance;
  without.rivals.clear();
  const FeatureSet known = fx.features.subset({"table"});
  BetaEstimator with_rivals(known, fx.deformation, fx.config.relevance, fx.config.estimator);
  BetaEstimator alone(known, fx.deformation, without, fx.config.estimator);
  with_rivals.setCandidates(fx.features);
  alone.setCandidates(fx.features);
  const int start = 9;
  const auto gradient = [&](const std::string& name) {
    WindowedFeature w(fx.features.feature(fx.features.find(name)), fx.features.kinematics(), fx.plan.waypoints, start,
                      fx.deformation);
    Eigen::VectorXd g;
    w.value(Eigen::VectorXd::Zero(7), g);
    return g;
  };
  // Mostly a correction of the distance from the person, with a little of the table in it.
  const Eigen::VectorXd human_push = (-gradient("human").normalized() - 0.3 * gradient("table").normalized()).normalized() * 6.0;
  const FeatureEstimate judged = with_rivals.estimateWithWindow(fx.plan, start, human_push).features[0];
  const FeatureEstimate unjudged = alone.estimateWithWindow(fx.plan, start, human_push).features[0];
  ASSERT_TRUE(judged.usable());
  EXPECT_DOUBLE_EQ(judged.beta, unjudged.beta);  // β̂ is the push's alone; only its weighing changes
  EXPECT_LT(judged.p_relevant, unjudged.p_relevant - 0.05);
  // Straight along the table it stays a relevant push.
  const Eigen::VectorXd table_push = gradient("table").normalized() * -6.0;
  EXPECT_GT(with_rivals.estimateWithWindow(fx.plan, start, table_push).features[0].p_relevant, 0.5);
  // A push that no feature of the task explains (orthogonal to every learnable gradient) has
  // only weak rivals, and that must not make it look relevant.
  const std::vector<std::string> learnable = fx.features.learnableNames();
  Eigen::MatrixXd gradients(7, static_cast<Eigen::Index>(learnable.size()));
  for (size_t i = 0; i < learnable.size(); ++i) gradients.col(static_cast<Eigen::Index>(i)) = gradient(learnable[i]);
  const Eigen::MatrixXd null_space = gradients.transpose().fullPivLu().kernel();
  ASSERT_GE(null_space.cols(), 1);
  const Eigen::VectorXd unexplained = null_space.col(0).normalized() * 6.0;
  const FeatureEstimate odd = with_rivals.estimateWithWindow(fx.plan, start, unexplained).features[0];
  const FeatureEstimate odd_alone = alone.estimateWithWindow(fx.plan, start, unexplained).features[0];
  ASSERT_TRUE(odd.usable());
  EXPECT_LE(odd.p_relevant, odd_alone.p_relevant + 1e-12);
}

}  // namespace
}  // namespace phri
