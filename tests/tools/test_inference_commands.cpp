// Black-box tests of `phri infer` and `phri fit-relevance`.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include <phri/formats/trajectory_file.hpp>
#include <phri/inference/relevance_model.hpp>
#include <phri/task/task_file.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

struct InferFixture {
  test::TempDir dir;
  std::string trajectory = dir.path("line.json");
  InferFixture() { writeTrajectoryFile(loadTask(test::defaultTask()).straightLine(), trajectory); }
  test::CommandResult run(const std::string& extra) {
    return test::runCli("infer --task " + test::defaultTask() + " --trajectory " + trajectory + " " + extra);
  }
};

TEST(InferCli, ReportsEveryKnownFeatureAndBothUpdates) {
  InferFixture fx;
  const auto result = fx.run("--push-time 4.1 --push 3,-4,2,1,0.5,0.2,0.1 --known table,cup --theta 0.1,-0.2");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto json = nlohmann::json::parse(result.out);
  ASSERT_EQ(json["features"].size(), 2u);
  for (const char* name : {"table", "cup"}) {
    const auto& f = json["features"][name];
    EXPECT_EQ(f["status"], "converged");
    EXPECT_EQ(f["u_star"].size(), 7u);
    EXPECT_LT(f["u_star_norm2"].get<double>(), f["u_h_norm2"].get<double>());
    EXPECT_GE(f["p_relevant"].get<double>(), 0.0);
    EXPECT_LE(f["p_relevant"].get<double>(), 1.0);
    // fixed: θ' = θ − α ΔΦ with α = 2 (shipped config), clipped to ±1.
    const double theta0 = std::string(name) == "table" ? 0.1 : -0.2;
    const double expected = std::clamp(theta0 - 2.0 * f["delta_phi"].get<double>(), -1.0, 1.0);
    EXPECT_NEAR(json["theta_fixed"][name].get<double>(), expected, 1e-12);
    // adaptive lies between no update and the fixed one.
    const double adaptive = json["theta_adaptive"][name].get<double>();
    EXPECT_LE(std::min(theta0, expected) - 1e-12, adaptive);
    EXPECT_GE(std::max(theta0, expected) + 1e-12, adaptive);
  }
  EXPECT_EQ(json["window_start"], 9);
  EXPECT_EQ(json["variant"], "authors");
}

TEST(InferCli, BadInputGivesOneLineAndExitCode2) {
  InferFixture fx;
  test::expectOneLineError(fx.run("--push-time 4 --push 1,2,3"), "--push: has 3 torques");
  test::expectOneLineError(fx.run("--push-time 4 --push 1,2,3,4,5,6,nan"), "--push: 'nan' is not finite");
  test::expectOneLineError(fx.run("--push-time 4 --push 1,2,3,4,5,6,7 --known table,elbow"), "feature 'elbow'");
  test::expectOneLineError(fx.run("--push-time 4 --push 1,2,3,4,5,6,7 --known table --theta 1,2"), "--theta: has 2 weights");
  test::expectOneLineError(fx.run("--push-time -3 --push 1,2,3,4,5,6,7"), "push time");
  test::expectOneLineError(fx.run("--push-time 4 --push 1,2,3,4,5,6,7 --config /nonexistent.yaml"), "/nonexistent.yaml: no such file");
}

TEST(FitRelevanceCli, FitsEachFeatureAndWritesAModelTheEstimatorReads) {
  test::TempDir dir;
  std::mt19937 rng(9);
  std::chi_squared_distribution<double> relevant(3.0), irrelevant(1.5);
  std::ostringstream csv;
  csv << "feature,relevant,beta\n";
  for (int i = 0; i < 3000; ++i) {
    csv << "table,1," << 0.4 * relevant(rng) << "\n" << "table,0," << 0.15 * irrelevant(rng) << "\n";
  }
  const std::string model_path = dir.path("model.yaml");
  const auto result = test::runCli("fit-relevance --samples " + dir.file("s.csv", csv.str()) + " --out " + model_path);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto json = nlohmann::json::parse(result.out);
  // Within 10%: the sampling spread of the ML estimate at 3000 samples (scipy's chi2.fit on
  // the same samples gives the same numbers to 1e-5).
  EXPECT_NEAR(json["fits"]["table"]["relevant"]["df"].get<double>(), 3.0, 0.3);
  EXPECT_NEAR(json["fits"]["table"]["irrelevant"]["df"].get<double>(), 1.5, 0.15);
  EXPECT_NEAR(json["fits"]["table"]["irrelevant"]["scale"].get<double>(), 0.15, 0.015);
  EXPECT_LT(json["fits"]["table"]["relevant"]["ks_statistic"].get<double>(), 0.05);
  const RelevanceModel model = RelevanceModel::load(model_path);
  EXPECT_NEAR(model.of("table").relevant.df, json["fits"]["table"]["relevant"]["df"].get<double>(), 1e-12);
  EXPECT_EQ(model.variant, BetaVariant::kAuthors);
}

TEST(FitRelevanceCli, BadRowsAreNamedByLine) {
  test::TempDir dir;
  const auto fit = [&](const std::string& csv) {
    return test::runCli("fit-relevance --samples " + dir.file("bad.csv", csv));
  };
  test::expectOneLineError(fit("feature,relevant,beta\ntable,1,0.5\ntable,2,0.3\n"), "bad.csv:3: relevant must be 0 or 1");
  test::expectOneLineError(fit("feature,relevant,beta\ntable,1,abc\n"), "bad.csv:2: beta: 'abc' is not a number");
  test::expectOneLineError(fit("feature,relevant,beta\ntable,1,nan\n"), "bad.csv:2: beta: 'nan' is not finite");
  test::expectOneLineError(fit("feature,relevant,beta\ntable,1,-0.5\n"), "bad.csv:2: beta must be positive");
  test::expectOneLineError(fit("feature,relevant,beta\ntable,1\n"), "bad.csv:2: has 2 columns");
  test::expectOneLineError(fit("feat,rel,b\n"), "bad.csv:1: header must name");
  test::expectOneLineError(fit("feature,relevant,beta\ntable,1,0.5\ntable,1,0.6\ntable,0,0.1\n"),
                     "feature 'table' needs at least 2 samples with relevant = 0");
  test::expectOneLineError(test::runCli("fit-relevance --samples /nonexistent.csv"), "/nonexistent.csv: cannot open");
}

TEST(FitRelevanceCli, EfficienciesGiveEachFeatureItsChanceEfficiencyAndBadRowsAreNamed) {
  test::TempDir dir;
  std::ostringstream samples, efficiencies;
  samples << "feature,relevant,beta\n";
  for (int i = 0; i < 20; ++i) samples << "table,1," << 1.0 + 0.1 * i << "\ntable,0," << 0.05 + 0.01 * i << "\n";
  efficiencies << "push,feature,corrected,rho\n";
  for (int i = 0; i < 20; ++i) efficiencies << i << ",table,cup,0.1\n" << i << ",table,table,0.9\n" << i << ",origin,cup,0.3\n";
  const std::string samples_path = dir.file("s.csv", samples.str());
  const std::string model_path = dir.path("model.yaml");
  const auto result = test::runCli("fit-relevance --samples " + samples_path + " --efficiencies " +
                                   dir.file("e.csv", efficiencies.str()) + " --out " + model_path);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const RelevanceModel model = RelevanceModel::load(model_path);
  EXPECT_NEAR(model.chance_efficiency.of("table"), 0.1, 1e-12);  // its own pushes left out
  EXPECT_NEAR(model.chance_efficiency.of("origin"), 0.3, 1e-12);
  const auto fit = [&](const std::string& csv) {
    return test::runCli("fit-relevance --samples " + samples_path + " --efficiencies " + dir.file("bad.csv", csv));
  };
  test::expectOneLineError(fit("push,feature,corrected,rho\n0,table,cup,1.2\n"), "bad.csv:2: rho must be in [0, 1]");
  test::expectOneLineError(fit("push,feature,corrected,rho\n0,table,cup\n"), "bad.csv:2: has 3 columns");
  test::expectOneLineError(fit("push,feature,rho\n"), "bad.csv:1: header must name the columns feature, corrected and rho");
  test::expectOneLineError(fit("push,feature,corrected,rho\n0,table,cup,0.2\n"), "'table' changed in 1 pushes");
}

}  // namespace
}  // namespace phri

namespace phri {
namespace {

TEST(FitRelevanceCli, AKColumnGivesFitsPerHypothesisSpaceSizeAndBadKIsNamed) {
  test::TempDir dir;
  std::mt19937 rng(4);
  std::chi_squared_distribution<double> relevant(3.0), irrelevant(1.5);
  std::ostringstream csv;
  csv << "feature,relevant,beta,k\n";
  for (int i = 0; i < 200; ++i) {
    csv << "table,1," << 0.4 * relevant(rng) << ",1\n" << "table,0," << 0.15 * irrelevant(rng) << ",1\n";
    csv << "table,1," << 0.8 * relevant(rng) << ",2\n" << "table,0," << 0.3 * irrelevant(rng) << ",2\n";
  }
  csv << "table,1,0.5,3\n";  // one K = 3 sample: that K falls back to the pooled fit
  const std::string model_path = dir.path("model.yaml");
  const auto result = test::runCli("fit-relevance --samples " + dir.file("s.csv", csv.str()) + " --out " + model_path);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto json = nlohmann::json::parse(result.out);
  // The ML fit's mean df·scale is the sample mean: K = 2's relevant β̂ are twice K = 1's.
  const auto mean = [&](const char* k) {
    const auto& f = json["fits"]["table"]["k"][k]["relevant"];
    return f["df"].get<double>() * f["scale"].get<double>();
  };
  EXPECT_NEAR(mean("2") / mean("1"), 2.0, 0.3);
  EXPECT_EQ(json["fits"]["table"]["k_pooled"], nlohmann::json::array({3}));
  const RelevanceModel model = RelevanceModel::load(model_path);
  EXPECT_EQ(model.by_k.at("table").size(), 2u);
  EXPECT_NE(model.fitted_on.find("s.csv"), std::string::npos);

  const std::string bad = dir.file("bad.csv", "feature,relevant,beta,k\ntable,1,0.5,0\n");
  test::expectOneLineError(test::runCli("fit-relevance --samples " + bad), "bad.csv:2: k must be a positive integer");
}

}  // namespace
}  // namespace phri
