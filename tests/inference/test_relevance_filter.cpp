// The sequential relevance filter.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <phri/config/inference_config.hpp>
#include <phri/inference/relevance_filter.hpp>
#include <phri/inference/relevance_model.hpp>
#include <phri/util/error.hpp>
#include "inference_support.hpp"

namespace phri {
namespace {

using test::byHand;

RelevanceFilterOptions options(double prior, double s) {
  RelevanceFilterOptions o;
  o.prior = prior;
  o.switch_probability = s;
  return o;
}

TEST(RelevanceFilter, TwoAndThreePushesMatchAHandComputation) {
  RelevanceFilter filter(options(0.5, 0.05));
  EXPECT_DOUBLE_EQ(filter.posterior("table"), 0.5);
  // Push 1, LR 3: 0.5·3 / (0.5·3 + 0.5) = 0.75.
  EXPECT_NEAR(filter.update("table", std::log(3.0)), 0.75, 1e-15);
  // Push 2, LR 1/2: predicted 0.75·0.95 + 0.25·0.05 = 0.725; 0.3625 / (0.3625 + 0.275).
  EXPECT_NEAR(filter.update("table", std::log(0.5)), 0.3625 / 0.6375, 1e-15);
  // Push 3, LR 4.
  EXPECT_NEAR(filter.update("table", std::log(4.0)), byHand(0.5, 0.05, {3.0, 0.5, 4.0}), 1e-14);
  EXPECT_NEAR(byHand(0.5, 0.05, {3.0, 0.5, 4.0}), 0.836802, 1e-6);
  // Features are independent chains.
  EXPECT_DOUBLE_EQ(filter.posterior("cup"), 0.5);
  RelevanceFilter other(options(0.2, 0.1));
  other.update("cup", std::log(2.0));
  EXPECT_NEAR(other.update("cup", std::log(7.0)), byHand(0.2, 0.1, {2.0, 7.0}), 1e-14);
}

TEST(RelevanceFilter, SwitchZeroIsTheNormalisedProductOfLikelihoodRatios) {
  RelevanceFilter filter(options(0.3, 0.0));
  const std::vector<double> llr = {0.7, -0.2, 1.1, -2.5};
  double sum = 0.0, p = 0.0;
  for (double l : llr) {
    p = filter.update("table", l);
    sum += l;
  }
  const double odds = 0.3 / 0.7 * std::exp(sum);
  EXPECT_NEAR(p, odds / (1.0 + odds), 1e-15);
}

TEST(RelevanceFilter, SwitchOneHalfGivesThePerPushProbabilityExactly) {
  const RelevanceModel model = loadInferenceConfig(defaultInferenceConfigPath()).relevance;
  ASSERT_EQ(model.prior_relevant, 0.5);
  RelevanceFilter filter(options(0.5, 0.5));
  for (double beta : {0.3, 5.0, 0.01, 1.7, 0.3}) {
    for (const char* feature : {"table", "cup"}) {
      EXPECT_EQ(filter.update(feature, model.logLikelihoodRatio(feature, beta)), model.probabilityRelevant(feature, beta))
          << feature << " β̂ " << beta;
    }
  }
}

// A confirmation is an observation of r: the next push starts from 1 − s (or s), not the prior.
TEST(RelevanceFilter, AConfirmedFeatureEntersItsNextPushFromTheConfirmedStateThroughTheSwitch) {
  RelevanceFilter filter(options(0.5, 0.05));
  filter.update("table", std::log(0.2));  // a push that looked irrelevant
  filter.confirm("table", true);
  EXPECT_GT(filter.posterior("table"), 1.0 - 1e-12);
  // Next push, LR 1/2: predicted 0.95; 0.95·0.5 / (0.95·0.5 + 0.05).
  EXPECT_NEAR(filter.update("table", std::log(0.5)), 0.475 / 0.525, 1e-12);
  filter.confirm("cup", false);  // a feature not pushed on yet in this task
  EXPECT_LT(filter.posterior("cup"), 1e-12);
  EXPECT_NEAR(filter.update("cup", std::log(2.0)), 0.1 / 1.05, 1e-12);  // predicted 0.05
  RelevanceFilter unconfirmed(options(0.5, 0.05));
  EXPECT_NEAR(unconfirmed.update("cup", std::log(2.0)), 2.0 / 3.0, 1e-15);  // from the prior
}

TEST(RelevanceFilter, ExtremeEvidenceKeepsThePosteriorStrictlyInsideZeroOne) {
  const RelevanceModel model = loadInferenceConfig(defaultInferenceConfigPath()).relevance;
  const double inf = std::numeric_limits<double>::infinity();
  RelevanceFilter filter(options(0.5, 0.05));
  for (double beta : {0.0, 1e-300, 1e6, inf, 0.0, inf, 1e-300, 1e6}) {
    for (const char* feature : {"table", "cup", "human"}) {
      const double llr = model.logLikelihoodRatio(feature, beta);
      EXPECT_TRUE(std::isfinite(llr)) << feature << " β̂ " << beta;
      const double p_push = model.probabilityRelevant(feature, beta);
      EXPECT_GE(p_push, 0.0);
      EXPECT_LE(p_push, 1.0);
      const double p = filter.update(feature, llr);
      EXPECT_GT(p, 0.0) << feature << " β̂ " << beta;
      EXPECT_LT(p, 1.0) << feature << " β̂ " << beta;
    }
  }
  // Even infinite ratios, repeated, stay inside.
  RelevanceFilter sure(options(0.5, 0.0));
  for (int i = 0; i < 100; ++i) EXPECT_LT(sure.update("table", inf), 1.0);
  for (int i = 0; i < 100; ++i) EXPECT_GT(sure.update("table", -inf), 0.0);
  EXPECT_THROW(sure.update("table", std::nan("")), InputError);
}

TEST(RelevanceFilter, OptionsOutOfRangeAreRefused) {
  EXPECT_THROW(RelevanceFilter(options(0.0, 0.05)), InputError);
  EXPECT_THROW(RelevanceFilter(options(1.0, 0.05)), InputError);
  EXPECT_THROW(RelevanceFilter(options(0.5, -0.1)), InputError);
  EXPECT_THROW(RelevanceFilter(options(0.5, 0.6)), InputError);
  EXPECT_THROW(RelevanceFilter(options(std::nan(""), 0.05)), InputError);
}

}  // namespace
}  // namespace phri
