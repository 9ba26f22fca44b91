// The β-estimator: u*, β̂ and P(relevant) of every known feature for one push.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace phri
