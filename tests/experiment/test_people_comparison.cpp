// The comparison of real and simulated pushes, weighted to the real classes' mix of conditions.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include <phri/experiment/people_comparison.hpp>

namespace phri {
namespace {

// Real and simulated pushes from the same per-condition distributions but different condition
// mixes: the composition-matched KS sees them alike, the unweighted one does not.
TEST(PeopleComparison, WeightsTheSimulatedMixToTheRealOne) {
  std::vector<ComparedValue> values;
  std::mt19937_64 rng(2);
  std::normal_distribution<double> noise(0.0, 0.5);
  const auto add = [&](const std::string& source, const std::string& condition, double centre, int n) {
    for (int i = 0; i < n; ++i) values.push_back({source, "u_h_norm", "table", "irrelevant", centre + noise(rng), condition});
  };
  add("real", "cup", 5.0, 300);        // the real class: mostly cup corrections (75 %)
  add("real", "accident", 12.0, 100);
  add("simulated", "cup", 5.0, 300);   // the experiment: as many bumps as cup corrections
  add("simulated", "accident", 12.0, 300);
  const std::vector<ComparisonRow> rows = compareValues(values);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].real_samples, 400);
  EXPECT_EQ(rows[0].simulated_samples, 600);
  EXPECT_LT(rows[0].ks, 0.08);
  EXPECT_GT(rows[0].ks_unweighted, 0.2);
  EXPECT_NEAR(rows[0].simulated_median, rows[0].real_median, 0.2);
  // A class only one source has is not compared.
  values.push_back({"real", "rho", "cup", "relevant", 0.5, "cup"});
  EXPECT_EQ(compareValues(values).size(), 1u);
}

}  // namespace
}  // namespace phri
