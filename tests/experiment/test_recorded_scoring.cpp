// Recorded-push scoring on the authors' pilot data, when ../shared is present.
#include <gtest/gtest.h>

#include <filesystem>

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

}  // namespace
}  // namespace phri
