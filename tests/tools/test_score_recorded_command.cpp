// Black-box tests of `phri score-recorded` on a synthetic file in the authors' schema.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <phri/task/task_file.hpp>
#include <phri/trajectory/deformation.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

using nlohmann::json;

json matrixJson(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (int r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

/// One record as the authors' files have it, with their "logged" ΔΦ computed here from the
/// whole trajectories (Φ(ξ_H) − Φ(ξ_R) over all waypoints), independently of phri's windowed sums.
json record(const Task& task, const Eigen::VectorXd& u_h, int start, std::vector<std::string> known,
            const std::string& corrected) {
  const Trajectory plan = task.straightLine();
  Eigen::MatrixXd deformed = plan.waypoints;
  TrajectoryDeformation(task.deformation_window, task.deformation_mu).apply(deformed, start, u_h);
  FeatureSet features = task.featureSet();
  const Eigen::VectorXd before = features.evaluate(plan.waypoints), after = features.evaluate(deformed);
  json dphi = json::object(), beta = json::object();
  for (const auto& name : known) {
    const std::string ours = name == "coffee" ? "cup" : name;
    dphi[name] = after[features.find(ours)] - before[features.find(ours)];
    beta[name] = 0.5;
  }
  return {{"run", "synthetic"}, {"participant", 0}, {"known", known}, {"corrected", corrected},
          {"u_h", std::vector<double>(u_h.data(), u_h.data() + u_h.size())}, {"deform_start_index", start},
          {"plan", matrixJson(plan.waypoints)}, {"deformed", matrixJson(deformed)},
          {"authors", {{"dPhi", dphi}, {"beta", beta}}}};
}

TEST(ScoreRecorded, SyntheticFileScoresGoodRecordsAndNamesBadOnes) {
  const Task task = loadTask(test::defaultTask());
  Eigen::VectorXd u(7);
  u << 4.0, -5.0, 2.0, 1.0, -0.5, 0.3, 0.1;
  json pushes = json::array();
  pushes.push_back(record(task, u, 9, {"table", "coffee"}, "table"));
  json short_push = record(task, u, 9, {"table"}, "table");
  short_push["u_h"].erase(6);
  pushes.push_back(short_push);
  json inconsistent = record(task, u, 9, {"table"}, "table");
  inconsistent["deformed"][10][3] = inconsistent["deformed"][10][3].get<double>() + 1e-3;
  pushes.push_back(inconsistent);
  pushes.push_back(record(task, -u, 15, {"human"}, "accident"));
  json null_push = record(task, u, 9, {"table"}, "table");
  null_push["u_h"][2] = nullptr;
  pushes.push_back(null_push);
  pushes.push_back(json("not a record"));

  test::TempDir dir;
  const std::string data = dir.file("pushes.json", json{{"pushes", pushes}}.dump());
  const std::string out = dir.path("scored");
  const auto result = test::runCli("score-recorded --data " + data + " --out " + out);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  for (const char* fragment : {"skipped push 1: u_h must be a list of 7 numbers", "skipped push 2: deformed is not plan + mu*H*u_h",
                               "skipped push 4: u_h[2] is not a number", "skipped push 5: is not a JSON object"}) {
    EXPECT_NE(result.err.find(fragment), std::string::npos) << fragment << " in:\n" << result.err;
  }
  std::ifstream csv(out + "/scores.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header, "push,feature,relevant,delta_phi,authors_delta_phi,u_star_norm2,beta_authors,beta_paper,authors_beta,p_relevant,p_relevant_sequential");
  std::vector<std::string> lines;
  while (std::getline(csv, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 3u);  // push 0: table, cup; push 3: human
  EXPECT_EQ(lines[0].rfind("0,table,1,", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1].rfind("0,cup,0,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("3,human,0,", 0), 0u) << lines[2];
  const json summary = json::parse(result.out);
  EXPECT_LE(summary["delta_phi"]["max_abs_difference"].get<double>(), 1e-12);
  EXPECT_EQ(summary["pushes_scored"], 2);
  EXPECT_EQ(summary["rejected"].size(), 4u);
  EXPECT_TRUE(std::filesystem::exists(out + "/report.md"));
}

// The report's one-feature table: the second push of a run is scored with the first as history.
TEST(ScoreRecorded, OneFeatureRunsAreSummarisedFromTheirSecondPush) {
  const Task task = loadTask(test::defaultTask());
  Eigen::VectorXd u(7);
  u << 4.0, -5.0, 2.0, 1.0, -0.5, 0.3, 0.1;
  json pushes = json::array();
  for (int index : {0, 1}) {
    json push = record(task, u, 9 + 3 * index, {"table"}, "table");
    push["run"] = "two_pushes";
    push["index"] = index;
    pushes.push_back(push);
  }
  test::TempDir dir;
  const auto result = test::runCli("score-recorded --data " + dir.file("pushes.json", json{{"pushes", pushes}}.dump()) +
                                   " --out " + dir.path("scored"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  std::ifstream csv(dir.path("scored") + "/scores.csv");
  std::string line;
  std::vector<double> sequential;
  std::getline(csv, line);
  while (std::getline(csv, line)) sequential.push_back(std::stod(line.substr(line.rfind(',') + 1)));
  ASSERT_EQ(sequential.size(), 2u);
  const json table = json::parse(result.out)["sequential"]["one_feature_runs"]["table relevant"];
  EXPECT_EQ(table["pushes"], 2);
  EXPECT_EQ(table["pushes_from_second"], 1);
  EXPECT_NEAR(table["mean_p_sequential_from_second"].get<double>(), sequential[1], 1e-12);
  EXPECT_NEAR(table["mean_p_sequential"].get<double>(), 0.5 * (sequential[0] + sequential[1]), 1e-12);
}

// --suggest: the monitor over every run, its files, and the report's section on it.
TEST(ScoreRecorded, SuggestWritesEachRunsVerdictEveryFeaturesShareAndTheReportsAlarmSection) {
  const Task task = loadTask(test::defaultTask());
  Eigen::VectorXd u(7);
  u << 4.0, -5.0, 2.0, 1.0, -0.5, 0.3, 0.1;
  json relevant = record(task, u, 9, {"table"}, "table"), irrelevant = record(task, u, 9, {"coffee"}, "table");
  relevant["run"] = "knows_table";
  irrelevant["run"] = "knows_cup";
  irrelevant["participant"] = 1;
  test::TempDir dir;
  const std::string data = dir.file("pushes.json", json{{"pushes", {relevant, irrelevant}}}.dump());
  const std::string out = dir.path("scored");
  const auto result = test::runCli("score-recorded --data " + data + " --out " + out + " --suggest");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto lines = [](const std::string& path) {
    std::ifstream in(path);
    std::vector<std::string> all;
    for (std::string line; std::getline(in, line);) all.push_back(line);
    return all;
  };
  const std::vector<std::string> suggestions = lines(out + "/suggestions.csv");
  ASSERT_EQ(suggestions.size(), 3u);  // header and one row per run
  EXPECT_EQ(suggestions[0], "participant,run,known,corrected,pushes_used,alarm,suggested,evidence,first_alarm_push");
  // Every learnable task feature's share of each push: the known one and the four candidates.
  const std::vector<std::string> efficiencies = lines(out + "/efficiencies.csv");
  ASSERT_EQ(efficiencies.size(), 11u) << efficiencies.size();
  EXPECT_EQ(efficiencies[0], "push,feature,corrected,rho");
  const json summary = json::parse(result.out)["misspecification"];
  EXPECT_EQ(summary["relevant_runs"], 1);
  EXPECT_EQ(summary["irrelevant"]["table"]["runs"], 1);
  EXPECT_NEAR(summary["chance_efficiency"]["origin"].get<double>(), 0.243, 1e-3);  // the shipped model's
  std::ifstream report(out + "/report.md");
  const std::string text((std::istreambuf_iterator<char>(report)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("## Misspecification alarm"), std::string::npos);
  EXPECT_NE(text.find("False alarms on runs whose correction was relevant: "), std::string::npos);
  // One push of the other participant is too few to fit each participant's chance efficiencies on.
  test::expectOneLineError(test::runCli("score-recorded --data " + data + " --out " + out + " --suggest --chance-held-out"),
                           "a chance efficiency needs");
}

TEST(ScoreRecorded, NotAPushFileIsAOneLineError) {
  test::TempDir dir;
  const auto result = test::runCli("score-recorded --data " + dir.file("x.json", "{\"runs\": []}") + " --out " + dir.path("o"));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("expected an object with a list 'pushes'"), std::string::npos) << result.err;
}

// Both flags only change the alarm's models; without --suggest there is no alarm to change.
TEST(ScoreRecorded, HeldOutWithoutSuggestIsAOneLineErrorNamingTheFlag) {
  test::TempDir dir;
  const std::string data = dir.file("x.json", "{\"pushes\": []}");
  for (const std::string flag : {"--held-out", "--chance-held-out"}) {
    const auto result = test::runCli("score-recorded --data " + data + " --out " + dir.path("o") + " " + flag);
    test::expectOneLineError(result, flag + " requires --suggest");
  }
}

}  // namespace
}  // namespace phri
