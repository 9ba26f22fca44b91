// The relevance fits per hypothesis-space size K, with the pooled fit as fallback.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <phri/inference/relevance_fit.hpp>
#include <phri/inference/relevance_model.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

TEST(RelevanceFit, FitsPerKWithAFallbackAndTheFileRecordsItAndRoundTrips) {
  std::vector<RelevanceSample> samples;
  // K = 1: relevant β̂ around 3, irrelevant around 0.1; K = 2: twice that; K = 3: too few.
  for (int i = 0; i < 40; ++i) {
    const double u = 0.5 + 0.025 * i;
    samples.push_back({"table", true, 3.0 * u, 1});
    samples.push_back({"table", false, 0.1 * u, 1});
    samples.push_back({"table", true, 6.0 * u, 2});
    samples.push_back({"table", false, 0.2 * u, 2});
  }
  for (int i = 0; i < 5; ++i) samples.push_back({"table", i % 2 == 0, 1.0 + i, 3});
  RelevanceFitOptions o;
  o.min_samples_per_k = 20;
  o.source = "samples.csv";
  const RelevanceFitResult fit = fitRelevance(samples, o);
  const RelevanceModel& m = fit.model;
  ASSERT_EQ(m.by_k.at("table").size(), 2u);
  EXPECT_NEAR(m.by_k.at("table").at(1).relevant.df * m.by_k.at("table").at(1).relevant.scale, 3.0 * 0.9875, 1e-6);  // mean
  EXPECT_EQ(&m.of("table", 3), &m.of("table"));  // too few samples: the pooled fit
  EXPECT_NE(&m.of("table", 1), &m.of("table"));
  // The same β̂ is more telling of relevance for a robot whose relevant β̂ are smaller (K = 1).
  EXPECT_GT(m.logLikelihoodRatio("table", 0.5, 1), m.logLikelihoodRatio("table", 0.5, 2));
  EXPECT_NE(m.fitted_on.find("samples.csv"), std::string::npos);
  EXPECT_EQ(fit.report["table"]["k_pooled"][0], 3);

  test::TempDir dir;
  m.save(dir.path("model.yaml"), "test");
  const RelevanceModel back = RelevanceModel::load(dir.path("model.yaml"));
  EXPECT_EQ(back.by_k.at("table").at(2).irrelevant.df, m.by_k.at("table").at(2).irrelevant.df);
  EXPECT_NE(back.fitted_on.find("min_samples_per_k"), std::string::npos);
  EXPECT_EQ(back.probabilityRelevant("table", 2.0, 1), m.probabilityRelevant("table", 2.0, 1));
  // An old file without by_k (the shipped format before per-K fits) loads as pooled.
  const std::string old = dir.file("old.yaml", "variant: authors\nfeatures:\n  table:\n    relevant: {df: 2, scale: 1}\n"
                                               "    irrelevant: {df: 1, scale: 0.1}\n");
  const RelevanceModel old_model = RelevanceModel::load(old);
  EXPECT_EQ(old_model.probabilityRelevant("table", 0.5, 1), old_model.probabilityRelevant("table", 0.5));
  const std::string bad_k = dir.file("bad.yaml", "variant: authors\nfeatures:\n  table:\n    relevant: {df: 2, scale: 1}\n"
                                                 "    irrelevant: {df: 1, scale: 0.1}\nby_k:\n  table:\n    zero:\n"
                                                 "      relevant: {df: 2, scale: 1}\n      irrelevant: {df: 1, scale: 0.1}\n");
  EXPECT_THROW(RelevanceModel::load(bad_k), InputError);
  samples.push_back({"cup", true, 1.0, 1});
  EXPECT_THROW(fitRelevance(samples, o), InputError);  // cup has no irrelevant samples
}

// A feature's chance efficiency: how much of the pushes about other features it explains.
TEST(ChanceEfficiency, IsTheMeanShareOfPushesAboutOtherFeaturesThatChangedIt) {
  std::vector<EfficiencySample> samples;
  for (int i = 0; i < 40; ++i) {
    samples.push_back({i, "origin", "table", 0.2 + 0.02 * (i % 2)});  // about another feature: counts
    samples.push_back({i, "origin", "origin", 0.9});                   // about itself: left out
    samples.push_back({i, "origin", "accident", 0.95});                // a bump: left out
    samples.push_back({i, "laptop", "cup", i % 2 == 0 ? 0.0 : 0.4});   // not changed half the time
  }
  const std::map<std::string, double> chance = fitChanceEfficiency(samples, "efficiencies.csv");
  EXPECT_NEAR(chance.at("origin"), 0.21, 1e-12);
  EXPECT_NEAR(chance.at("laptop"), 0.4, 1e-12);  // the pushes that did not change it say nothing

  // In the model file, and what a feature without its own rate gets.
  test::TempDir dir;
  RelevanceModel m;
  m.features["table"] = {{2.0, 1.0}, {1.0, 0.1}};
  m.chance_efficiency.rates = chance;
  m.save(dir.path("model.yaml"), "test");
  const RelevanceModel back = RelevanceModel::load(dir.path("model.yaml"));
  EXPECT_EQ(back.chance_efficiency.rates, chance);
  EXPECT_EQ(back.chance_efficiency.of("human"), chance.at("laptop"));  // no rate: the largest, so it is not favoured
  EXPECT_EQ(RelevanceModel{}.chance_efficiency.of("human"), 1.0);  // none at all: ρ as it is

  // Refused, naming the input.
  samples.push_back({0, "cup", "table", 1.5});
  EXPECT_NE(test::errorOf([&] { fitChanceEfficiency(samples, "efficiencies.csv"); }).find("outside [0, 1]"), std::string::npos);
  samples.back().rho = 0.3;  // cup: one push about another feature, too few
  EXPECT_NE(test::errorOf([&] { fitChanceEfficiency(samples, "efficiencies.csv"); }).find("'cup' changed in 1"), std::string::npos);
  EXPECT_EQ(fitChanceEfficiency(samples, "efficiencies.csv", 20, true).count("cup"), 0u);  // skipped, the rest fitted
  EXPECT_NE(test::errorOf([&] { fitChanceEfficiency({}, "efficiencies.csv"); }).find("no chance efficiency to fit"),
            std::string::npos);
  const std::string table = "variant: authors\nfeatures:\n  table:\n    relevant: {df: 2, scale: 1}\n    irrelevant: {df: 1, scale: 0.1}\n";
  for (const char* bad : {"chance_efficiency:\n  table: 0\n", "chance_efficiency:\n  table: 1.5\n", "chance_efficiency:\n  table: .nan\n",
                          "chance_efficiency: 0.2\n"}) {
    const std::string path = dir.file("bad.yaml", table + bad);
    const std::string error = test::errorOf([&] { RelevanceModel::load(path); });
    EXPECT_NE(error.find("chance_efficiency"), std::string::npos) << bad << ": " << error;
  }
}

// The rival strength's normals per r: pushes about the feature, and every other push.
TEST(RivalStrength, FitsAreTheNormalsOfThePushesAboutTheFeatureAndOfTheRest) {
  RelevanceModel model;
  model.chance_efficiency.rates = {{"table", 0.2}, {"cup", 0.05}};
  std::vector<EfficiencySample> samples;
  std::vector<double> relevant, irrelevant;
  for (int i = 0; i < 60; ++i) {
    const bool about_table = i % 3 != 0;
    // The table's rival is the cup: strength ln(ρ_cup / 0.05).
    const double rho_cup = about_table ? 0.05 * std::exp(0.2 + 0.01 * i) : 0.05 * std::exp(1.5 + 0.02 * i);
    (about_table ? relevant : irrelevant).push_back(std::log(rho_cup / 0.05));
    samples.push_back({i, "table", about_table ? "table" : (i % 2 ? "cup" : "accident"), 0.6});
    samples.push_back({i, "cup", about_table ? "table" : (i % 2 ? "cup" : "accident"), rho_cup});
  }
  const auto moments = [](const std::vector<double>& v) {
    double mean = 0.0, ss = 0.0;
    for (double x : v) mean += x / v.size();
    for (double x : v) ss += (x - mean) * (x - mean);
    return std::pair{mean, std::sqrt(ss / v.size())};
  };
  const auto fits = fitRivalStrength(samples, model, "efficiencies.csv");
  ASSERT_EQ(fits.count("table"), 1u);
  EXPECT_NEAR(fits.at("table").relevant.mean, moments(relevant).first, 1e-12);
  EXPECT_NEAR(fits.at("table").relevant.sd, moments(relevant).second, 1e-12);
  EXPECT_NEAR(fits.at("table").irrelevant.mean, moments(irrelevant).first, 1e-12);  // accidents count as irrelevant
  EXPECT_NEAR(fits.at("table").irrelevant.sd, moments(irrelevant).second, 1e-12);
  // The cup has 10 pushes about it, fewer than the 20 a fit needs of each r: no rival evidence.
  EXPECT_EQ(fits.count("cup"), 0u);
  samples.push_back({0, "cup", "table", -0.1});
  EXPECT_NE(test::errorOf([&] { fitRivalStrength(samples, model, "efficiencies.csv"); }).find("outside [0, 1]"), std::string::npos);
}

}  // namespace
}  // namespace phri
