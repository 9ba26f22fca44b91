// Recorded-push scoring on the authors' pilot data, when ../shared is present.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <random>

#include <phri/config/inference_config.hpp>
#include <phri/experiment/recorded_scoring.hpp>
#include <phri/formats/recorded_pushes.hpp>
#include <phri/task/task_file.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

TEST(ScoreRecorded, RealPilotPushesReproduceTheAuthorsDeltaPhi) {
  const std::string path = test::sourcePath("../shared/data/authors-pilot/pushes.json");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "skipped: no data (" << path << ")";
  const Task task = loadTask(test::defaultTask());
  const InferenceConfig config = loadInferenceConfig(defaultInferenceConfigPath());
  const RecordedPushFile data = readRecordedPushes(path, 7, task.deformation_window, task.deformation_mu);
  EXPECT_EQ(data.pushes.size(), 554u);
  EXPECT_TRUE(data.rejected.empty()) << data.rejected.front();
  const auto rows = scoreRecordedPushes(data, task, config);
  ASSERT_GT(rows.size(), 800u);
  for (const auto& row : rows) {
    EXPECT_NEAR(row.delta_phi, row.authors_delta_phi, 1e-9) << "push " << row.push << " " << row.feature;
    // u* converged and feasible on every push that changed the feature.
    if (row.delta_phi != 0.0) EXPECT_EQ(row.status, CorrectionStatus::kConverged) << "push " << row.push << " " << row.feature;
  }
}

// Three participants' table rows, one run each: relevant pushes efficient, irrelevant ones not.
std::vector<ScoredFeature> syntheticRows() {
  std::mt19937_64 rng(5);
  std::lognormal_distribution<double> relevant(0.0, 0.5), irrelevant(std::log(0.05), 0.5);
  std::vector<ScoredFeature> rows;
  for (int participant = 0; participant < 3; ++participant) {
    for (int i = 0; i < 20; ++i) {
      ScoredFeature row;
      row.push = static_cast<int>(rows.size());
      row.participant = participant;
      row.run = "run" + std::to_string(participant) + (i % 2 == 0 ? "_relevant" : "_irrelevant");
      row.feature = "table";
      row.relevant = i % 2 == 0;
      row.corrected = row.relevant ? "table" : "cup";
      row.known_count = 1;
      row.beta_authors = row.relevant ? relevant(rng) : irrelevant(rng);
      row.status = CorrectionStatus::kConverged;
      rows.push_back(row);
    }
  }
  return rows;
}

TEST(RecordedHeldOut, EachParticipantIsScoredByAModelFittedWithoutTheirPushes) {
  const InferenceConfig config = loadInferenceConfig(defaultInferenceConfigPath());
  std::vector<ScoredFeature> rows = syntheticRows();
  const std::vector<ScoredFeature> before = rescoreHeldOut(rows, config);
  // Participant 0's own pushes change: their scores stay; the others', whose models they are in, move.
  for (ScoredFeature& row : rows) {
    if (row.participant == 0 && row.relevant) row.beta_authors *= 0.1;
  }
  const std::vector<ScoredFeature> after = rescoreHeldOut(rows, config);
  ASSERT_EQ(after.size(), before.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    SCOPED_TRACE("row " + std::to_string(i));
    if (rows[i].participant == 0) continue;
    EXPECT_NE(after[i].log_likelihood_ratio, before[i].log_likelihood_ratio);
  }
  const ScoredFeature& unchanged_row = rows[1];  // participant 0, irrelevant, β̂ as before
  ASSERT_EQ(unchanged_row.participant, 0);
  EXPECT_EQ(after[1].log_likelihood_ratio, before[1].log_likelihood_ratio);
  EXPECT_EQ(after[1].p_relevant, before[1].p_relevant);
  // The sequential posterior follows the new ratios: the run's filter, pushes in order.
  RelevanceFilter filter(config.learner.relevance);
  double posterior = 0.0;
  const ScoredFeature* last = nullptr;
  for (const ScoredFeature& row : after) {
    if (row.run != "run2_relevant") continue;
    posterior = filter.update("table", row.log_likelihood_ratio);
    last = &row;
  }
  ASSERT_NE(last, nullptr);
  EXPECT_DOUBLE_EQ(last->p_relevant_sequential, posterior);
  EXPECT_GT(posterior, 0.9);  // efficient pushes, relevant for a model that has not seen them too
}

TEST(RecordedHeldOut, RivalFitsAreMadeOnTheOtherParticipantsToo) {
  InferenceConfig config = loadInferenceConfig(defaultInferenceConfigPath());
  ASSERT_TRUE(config.relevance.usesRivals());
  std::vector<ScoredFeature> rows = syntheticRows();
  // Relevant table pushes: the table explains them, nothing else does; the irrelevant ones are
  // cup corrections that the cup explains far beyond its chance.
  for (ScoredFeature& row : rows) {
    const double spread = 1.0 + 0.02 * (row.push % 10);
    row.push_efficiencies = row.relevant ? std::map<std::string, double>{{"table", 0.7}, {"cup", 0.01 * spread}, {"human", 0.1}}
                                         : std::map<std::string, double>{{"table", 0.05}, {"cup", 0.5 * spread}, {"human", 0.1}};
  }
  const std::vector<ScoredFeature> with_rivals = rescoreHeldOut(rows, config);
  config.relevance.rivals.clear();
  const std::vector<ScoredFeature> beta_alone = rescoreHeldOut(rows, config);
  for (size_t i = 0; i < rows.size(); ++i) {
    SCOPED_TRACE("row " + std::to_string(i));
    if (rows[i].relevant) {
      EXPECT_GE(with_rivals[i].log_likelihood_ratio, beta_alone[i].log_likelihood_ratio);
    } else {
      EXPECT_LT(with_rivals[i].log_likelihood_ratio, beta_alone[i].log_likelihood_ratio - 1.0);
    }
  }
}

TEST(RecordedHeldOut, TooFewPushesOfTheOthersToFitIsAnErrorNamingTheParticipant) {
  const InferenceConfig config = loadInferenceConfig(defaultInferenceConfigPath());
  std::vector<ScoredFeature> rows = syntheticRows();
  rows.resize(21);  // participant 0's rows and one of participant 1's: nothing to fit participant 0's model on
  const std::string error = test::errorOf([&] { rescoreHeldOut(rows, config); });
  EXPECT_NE(error.find("without participant 0"), std::string::npos) << error;
}

}  // namespace
}  // namespace phri
