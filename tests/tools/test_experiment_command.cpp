// `phri experiment offline|online` at tiny sizes: the outputs exist, agree with each other and
// are reproducible. These check the machinery, not the scientific result.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <nlohmann/json.hpp>
#include <sstream>

#include <phri/inference/relevance_model.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

/// Rows of a CSV as maps from header to cell.
std::vector<std::map<std::string, std::string>> readCsv(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();  // an empty last cell
    if (header.empty()) {
      header = cells;
      continue;
    }
    EXPECT_EQ(cells.size(), header.size()) << path << ": " << line;
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

TEST(ExperimentCli, OfflineWritesConsistentReproducibleOutputs) {
  test::TempDir dir;
  const std::string args = "experiment offline --participants 2 --trials 1 --seed 3 --out ";
  const auto first = test::runCli(args + dir.path("a"));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(first.err.find("ETA"), std::string::npos) << "progress bar on stderr";
  for (const char* file : {"samples.csv", "trials.csv", "participants.csv", "relevance.yaml", "summary.json", "report.md",
                           "offline_histograms.png", "offline_means.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.path("a") + "/" + file)) << file;
  }
  const auto trials = readCsv(dir.path("a/trials.csv"));
  // participants × (3 features + accidental bumps) × trials: the shipped people are calibrated.
  ASSERT_EQ(trials.size(), 2u * 4u * 1u);
  int detected = 0, pushes = 0;
  for (const auto& t : trials) {
    detected += t.at("detected") == "1";
    pushes += std::stoi(t.at("pushes"));
  }
  EXPECT_GT(pushes, detected) << "calibrated people push more than once in some trials";
  // Every detected push is scored for every (hypothesis space ⊆ {table, human, cup}, known
  // feature) pair: 3 features × 4 subsets each = 12 samples.
  const auto samples = readCsv(dir.path("a/samples.csv"));
  EXPECT_EQ(samples.size(), static_cast<size_t>(12 * pushes));
  for (const auto& s : samples) EXPECT_EQ(s.at("relevant") == "1", s.at("feature") == s.at("corrected"));
  const auto summary = nlohmann::json::parse(slurp(dir.path("a/summary.json")));
  EXPECT_EQ(summary["samples"].get<size_t>(), samples.size());
  EXPECT_EQ(summary["trials_detected"].get<int>(), detected);
  const RelevanceModel model = RelevanceModel::load(dir.path("a/relevance.yaml"));
  EXPECT_EQ(model.variant, BetaVariant::kAuthors);
  EXPECT_EQ(model.features.size(), 3u);
  EXPECT_NE(slurp(dir.path("a/report.md")).find("F(1,1)"), std::string::npos);  // 2 participants

  const auto again = test::runCli(args + dir.path("b") + " --no-report");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  for (const char* file : {"samples.csv", "trials.csv", "participants.csv", "relevance.yaml"}) {
    EXPECT_EQ(slurp(dir.path("a") + "/" + file), slurp(dir.path("b") + "/" + file)) << file;
  }
  const auto other = test::runCli("experiment offline --participants 2 --trials 1 --seed 4 --no-report --out " + dir.path("c"));
  EXPECT_FALSE(std::filesystem::exists(dir.path("c/report.md")));
  ASSERT_EQ(other.exit_code, 0) << other.err;
  EXPECT_NE(slurp(dir.path("a/samples.csv")), slurp(dir.path("c/samples.csv")));

  // The first person model stays selectable: one push per trial, no accidents.
  const auto wrench = test::runCli(args + dir.path("w") + " --no-report --person-model wrench");
  ASSERT_EQ(wrench.exit_code, 0) << wrench.err;
  const auto wrench_trials = readCsv(dir.path("w/trials.csv"));
  ASSERT_EQ(wrench_trials.size(), 2u * 3u * 1u);
  for (const auto& t : wrench_trials) EXPECT_LE(std::stoi(t.at("pushes")), 1);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir.path("w/summary.json")))["person_model"], "wrench");
}

TEST(ExperimentCli, OnlineWritesConsistentReproducibleOutputs) {
  test::TempDir dir;
  const std::string args = "experiment online --participants 2 --trials 1 --tasks 1,2 --seed 5 --out ";
  const auto first = test::runCli(args + dir.path("a"));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  for (const char* file : {"runs.csv", "theta_path.csv", "participants.csv", "summary.json", "report.md", "online_regret.png",
                           "online_path.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.path("a") + "/" + file)) << file;
  }
  const auto runs = readCsv(dir.path("a/runs.csv"));
  ASSERT_EQ(runs.size(), 2u * 2u * 4u * 1u);  // participants × tasks × methods (fixed, adaptive, sequential, +suggest) × trials
  for (const auto& r : runs) {
    // Only sequential+suggest accepts features, each a candidate an alarm named, none twice;
    // the first is the first alarm's when that alarm named one.
    if (r.at("accepted") != "none") {
      EXPECT_EQ(r.at("method"), "sequential+suggest");
      EXPECT_GT(std::stoi(r.at("first_alarm_push")), 0);
      std::vector<std::string> accepted;
      std::stringstream in(r.at("accepted"));
      for (std::string feature; std::getline(in, feature, '+');) accepted.push_back(feature);
      ASSERT_FALSE(accepted.empty());
      EXPECT_EQ(std::set<std::string>(accepted.begin(), accepted.end()).size(), accepted.size()) << r.at("accepted");
      for (const auto& f : accepted) EXPECT_TRUE(f == "table" || f == "cup" || f == "human" || f == "laptop" || f == "origin") << f;
      if (r.at("suggestion") != "unexplained") EXPECT_EQ(accepted.front(), r.at("suggestion"));
    }
    EXPECT_EQ(r.at("suggestion") == "none", r.at("first_alarm_push") == "0");
  }
  std::map<std::string, int> cells;
  for (const auto& r : runs) ++cells[r.at("participant") + "/" + r.at("task") + "/" + r.at("method")];
  EXPECT_EQ(cells.size(), runs.size());
  // The θ̂ path of each run: starts at the initial θ̂ (0), its length is the run's path_length.
  const auto steps = readCsv(dir.path("a/theta_path.csv"));
  for (const auto& r : runs) {
    std::vector<double> theta;
    for (const auto& s : steps) {
      if (s.at("participant") == r.at("participant") && s.at("task") == r.at("task") && s.at("method") == r.at("method")) {
        theta.push_back(std::stod(s.at("theta")));
      }
    }
    ASSERT_FALSE(theta.empty());
    EXPECT_EQ(theta.front(), 0.0);
    double length = 0.0;
    for (size_t k = 1; k < theta.size(); ++k) length += std::abs(theta[k] - theta[k - 1]);
    EXPECT_NEAR(length, std::stod(r.at("path_length")), 1e-9);
    EXPECT_NEAR(theta.back(), std::stod(r.at("theta_final")), 1e-12);
    // One step per push at most, and one more where a feature was accepted.
    EXPECT_LE(static_cast<int>(theta.size()) - 1, std::stoi(r.at("interactions")) + (r.at("accepted") != "none"));
    // Every feature's weight: the known one's column repeats `theta`; an accepted feature's is
    // empty until its acceptance and filled from then on.
    const std::string known = r.at("task") == "1" ? "table" : "cup";
    std::vector<const std::map<std::string, std::string>*> run_steps;
    for (const auto& s : steps) {
      if (s.at("participant") == r.at("participant") && s.at("task") == r.at("task") && s.at("method") == r.at("method")) run_steps.push_back(&s);
    }
    for (const auto* s : run_steps) EXPECT_EQ(std::stod(s->at("theta_" + known)), std::stod(s->at("theta")));
    if (r.at("accepted") != "none") {
      const std::string first = r.at("accepted").substr(0, r.at("accepted").find('+'));
      EXPECT_EQ(run_steps.front()->at("theta_" + first), "");
      EXPECT_NE(run_steps.back()->at("theta_" + first), "");
    }
    EXPECT_EQ(r.at("relevant"), r.at("task") == "1" ? "1" : "0");
    EXPECT_EQ(r.at("reached_goal"), "1");
    EXPECT_GE(std::stod(r.at("regret_features")), 0.0);
  }
  // Each push's ΔΦ of every feature the estimator scored, known or candidate, beside its ρ.
  const auto pushes = readCsv(dir.path("a/pushes.csv"));
  ASSERT_FALSE(pushes.empty());
  for (const auto& p : pushes) {
    for (const char* feature : {"table", "cup", "human", "laptop", "origin"}) {
      ASSERT_TRUE(p.count(std::string("dphi_") + feature)) << feature;
      EXPECT_TRUE(std::isfinite(std::stod(p.at(std::string("dphi_") + feature)))) << feature;
    }
  }
  const std::string report = slurp(dir.path("a/report.md"));
  for (const char* verdict : {"**H1, adaptive**", "**H2, adaptive**", "**H1, sequential**", "**H2, sequential**",
                              "margin 5 % of fixed's regret", "relevant, adaptive vs sequential"}) {
    EXPECT_NE(report.find(verdict), std::string::npos) << verdict;
  }

  const auto again = test::runCli(args + dir.path("b") + " --no-report");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  for (const char* file : {"runs.csv", "theta_path.csv"}) {
    EXPECT_EQ(slurp(dir.path("a") + "/" + file), slurp(dir.path("b") + "/" + file)) << file;
  }
}

// The reference methods: the robot also knows the corrected feature from the start. On a relevant
// task that is the robot it already was, so every run is the same; on an irrelevant one it learns
// the feature the person corrects, and its path changes.
TEST(ExperimentCli, KnowingTheCorrectedFeatureChangesOnlyTheIrrelevantTasks) {
  test::TempDir dir;
  const auto out = test::runCli("experiment online --participants 2 --trials 1 --tasks 1,2 --seed 5 --no-report "
                                "--methods sequential,sequential+corrected --out " + dir.path("a"));
  ASSERT_EQ(out.exit_code, 0) << out.err;
  const auto runs = readCsv(dir.path("a/runs.csv"));
  ASSERT_EQ(runs.size(), 2u * 2u * 2u);
  std::map<std::string, std::map<std::string, std::string>> sequential;
  for (const auto& r : runs) {
    if (r.at("method") == "sequential") sequential[r.at("participant") + "/" + r.at("task")] = r;
  }
  int irrelevant_changed = 0;
  for (const auto& r : runs) {
    if (r.at("method") != "sequential+corrected") continue;
    auto same = sequential.at(r.at("participant") + "/" + r.at("task"));
    same["method"] = r.at("method");
    if (r.at("task") == "1") {
      EXPECT_EQ(r, same) << "participant " << r.at("participant");
    } else {
      irrelevant_changed += r.at("phi_table") != same.at("phi_table");
      EXPECT_EQ(r.at("accepted"), "none");
    }
  }
  EXPECT_GE(irrelevant_changed, 1);
  test::expectOneLineError(test::runCli("experiment online --methods adaptive,oracle --out " + dir.path("x")), "--methods");
}

TEST(ExperimentCli, BadOptionsGiveOneLineErrors) {
  test::TempDir dir;
  test::expectOneLineError(test::runCli("experiment offline --participants 0 --out " + dir.path("x")), "--participants");
  test::expectOneLineError(test::runCli("experiment offline --trials 1"), "--out");
  test::expectOneLineError(test::runCli("experiment online --tasks 1,5 --out " + dir.path("x")), "--tasks");
  test::expectOneLineError(test::runCli("experiment online --tasks 1.5 --out " + dir.path("x")), "--tasks");
  test::expectOneLineError(test::runCli("experiment online --relevance " + dir.path("none.yaml") + " --out " + dir.path("x")),
                           "--relevance");
  test::expectOneLineError(test::runCli("experiment online --config " + dir.path("") + " --out " + dir.path("x")),
                           "arm_sim.yaml");
  test::expectOneLineError(test::runCli("experiment sideways --out " + dir.path("x")), "subcommand");
}

}  // namespace
}  // namespace phri
