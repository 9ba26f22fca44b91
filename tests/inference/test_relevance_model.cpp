// The relevance model: P(relevant | β̂) from the fitted χ² distributions.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <phri/inference/relevance_model.hpp>
#include <phri/util/error.hpp>
#include "inference_support.hpp"

namespace phri {
namespace {

using test::Fixture;

TEST(RelevanceModel, PosteriorNeverFallsAsBetaGrows) {
  Fixture fx;
  for (const std::string name : {"table", "cup", "human"}) {
    for (int k : {0, 1, 2, 3}) {  // the pooled fits and those per hypothesis-space size K
      double previous = 0.0;
      for (double beta = 1e-6; beta < 1e7; beta *= 1.5) {
        const double p = fx.config.relevance.probabilityRelevant(name, beta, k);
        EXPECT_GE(p, previous - 1e-12) << name << " K " << k << " at β̂ = " << beta;
        previous = p;
      }
    }
  }
  RelevanceModel raw = fx.config.relevance;
  raw.monotone_in_beta = false;
  // Without the hold, the real-data fits invert for very efficient pushes (longer irrelevant tail).
  EXPECT_LT(raw.probabilityRelevant("table", 1e3), 0.01);
}

TEST(RelevanceModel, PosteriorIsFiniteAndBoundedForExtremeBeta) {
  Fixture fx;
  for (const std::string name : {"table", "cup", "human", "laptop"}) {
    for (double beta : {0.0, 1e-300, 1e-8, 0.3, 5.0, 1e6, 1e300, std::numeric_limits<double>::infinity()}) {
      const double p = fx.config.relevance.probabilityRelevant(name, beta);
      EXPECT_TRUE(std::isfinite(p)) << name << " " << beta;
      EXPECT_GE(p, 0.0);
      EXPECT_LE(p, 1.0);
    }
    // Irrelevant corrections have β̂ near 0, relevant ones large (the authors' fits).
    EXPECT_LT(fx.config.relevance.probabilityRelevant(name, 0.01), 0.5) << name;
    EXPECT_GT(fx.config.relevance.probabilityRelevant(name, 3.0), 0.5) << name;
  }
  EXPECT_THROW(fx.config.relevance.probabilityRelevant("table", std::nan("")), InputError);
  EXPECT_THROW(fx.config.relevance.probabilityRelevant("table", -1.0), InputError);
}

TEST(RelevanceModel, RivalEvidenceFallsWithTheRivalsStrengthAndStaysBounded) {
  Fixture fx;
  const RelevanceModel& model = fx.config.relevance;
  const auto [low, high] = model.rivalStrengthRange();
  ASSERT_LT(low, high);
  for (const std::string name : {"table", "cup", "human"}) {
    ASSERT_TRUE(model.rivals.count(name)) << name;
    double previous = std::numeric_limits<double>::infinity();
    for (double s = low - 1.0; s <= high + 1.0; s += 0.01) {
      const double llr = model.rivalLogLikelihoodRatio(name, s);
      EXPECT_LE(llr, previous + 1e-12) << name << " at s = " << s;
      // The outlier share bounds what one push can say, however far from both fits it lies.
      EXPECT_LT(std::abs(llr), 5.0) << name << " at s = " << s;
      previous = llr;
    }
    // A push that another feature explains far beyond its chance is evidence against this one.
    EXPECT_LT(model.rivalLogLikelihoodRatio(name, high), -1.0) << name;
  }
  RelevanceModel normals_alone = model;
  normals_alone.rival_outlier_share = 0.0;
  EXPECT_GT(normals_alone.rivalLogLikelihoodRatio("cup", low), 20.0);  // what the share guards against
}

TEST(RelevanceModel, RivalStrengthIsTheBestOtherFeatureAgainstItsChance) {
  RelevanceModel model;
  model.chance_efficiency.rates = {{"table", 0.2}, {"cup", 0.05}, {"human", 0.5}};
  // cup: 0.2 / 0.05 = 4 beats human: 0.5 / 0.5 = 1; the feature itself does not count.
  EXPECT_NEAR(*model.rivalStrength("table", {{"table", 0.9}, {"cup", 0.2}, {"human", 0.5}}), std::log(4.0), 1e-12);
  // A feature the push does not change still counts, at the floor.
  EXPECT_NEAR(*model.rivalStrength("table", {{"table", 0.9}, {"cup", 0.0}}),
              std::log(RelevanceModel::kRivalFloor / 0.05), 1e-12);
  EXPECT_FALSE(model.rivalStrength("table", {{"table", 0.9}}).has_value());
  // Without a fit a feature takes no evidence from its rivals.
  EXPECT_EQ(model.rivalLogLikelihoodRatio("table", 1.0), 0.0);
  model.rivals["table"] = {{0.5, 0.3}, {1.5, 0.8}};
  EXPECT_THROW(model.rivalLogLikelihoodRatio("table", std::nan("")), InputError);
  EXPECT_THROW(model.rivalLogLikelihoodRatio("table", std::numeric_limits<double>::infinity()), InputError);
}

TEST(RelevanceModel, RivalFitsSurviveTheFileAndBadOnesAreNamed) {
  Fixture fx;
  test::TempDir dir;
  fx.config.relevance.save(dir.path("model.yaml"), "test");
  const RelevanceModel back = RelevanceModel::load(dir.path("model.yaml"));
  ASSERT_EQ(back.rivals.size(), fx.config.relevance.rivals.size());
  for (const auto& [name, fit] : fx.config.relevance.rivals) {
    EXPECT_DOUBLE_EQ(back.rivals.at(name).relevant.mean, fit.relevant.mean) << name;
    EXPECT_DOUBLE_EQ(back.rivals.at(name).irrelevant.sd, fit.irrelevant.sd) << name;
  }
  EXPECT_DOUBLE_EQ(back.rival_outlier_share, fx.config.relevance.rival_outlier_share);
  const auto expectError = [&](const std::string& body, const std::string& names) {
    const std::string bad =
        dir.file("bad.yaml", "variant: authors\ndefault: {relevant: {df: 1, scale: 1}, irrelevant: {df: 1, scale: 1}}\n" + body);
    try {
      RelevanceModel::load(bad);
      ADD_FAILURE() << "loaded: " << body;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
    }
  };
  expectError("rival_strength: {table: {relevant: {mean: 0, sd: 0}, irrelevant: {mean: 1, sd: 1}}}\n",
              "rival_strength: table: relevant: sd");
  expectError("rival_strength: {table: {relevant: {mean: 0, sd: 1}}}\n", "rival_strength: table");
  expectError("rival_strength: [1, 2]\n", "rival_strength");
  expectError("rival_outlier_share: 1.5\n", "rival_outlier_share");
}

}  // namespace
}  // namespace phri
