// The two-sample Kolmogorov–Smirnov test, plain and weighted.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <phri/evaluation/ks_test.hpp>
#include <phri/util/error.hpp>

namespace phri {
namespace {

TEST(KsTest, MatchesAHandComputationAndItsLimits) {
  // ECDFs of {1,2,3} and {2.5}: at 2 they are 2/3 and 0 → D = 2/3.
  EXPECT_NEAR(twoSampleKs({1, 2, 3}, {2.5}).statistic, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(twoSampleKs({1, 2, 3}, {1, 2, 3}).statistic, 0.0, 1e-12);
  EXPECT_NEAR(twoSampleKs({0, 1}, {5, 6}).statistic, 1.0, 1e-12);
  // Two large samples of one distribution: small D, p far from 0; shifted by 1 sd: p ≈ 0.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> a(2000), b(2000), c(2000);
  for (auto* v : {&a, &b, &c}) {
    for (double& x : *v) x = normal(rng);
  }
  for (double& x : c) x += 1.0;
  EXPECT_GT(twoSampleKs(a, b).p_value, 0.01);
  EXPECT_LT(twoSampleKs(a, c).p_value, 1e-10);
  // Weights: a sample that is half 0s and half 1s, weighted to all 1s, matches {1}.
  EXPECT_NEAR(twoSampleKs({1.0}, {0.0, 1.0}, {0.0, 1.0}).statistic, 0.0, 1e-12);
  EXPECT_NEAR(twoSampleKs({1.0}, {0.0, 1.0}).statistic, 0.5, 1e-12);
  EXPECT_NEAR(twoSampleKs(a, b, std::vector<double>(b.size(), 3.0)).p_value, twoSampleKs(a, b).p_value, 1e-12);
  EXPECT_THROW(twoSampleKs({1.0}, {1.0}, {0.0}), InputError);
  EXPECT_THROW(twoSampleKs({1.0}, {1.0}, {-1.0}), InputError);
  EXPECT_THROW(twoSampleKs({}, {1.0}), InputError);
  EXPECT_THROW(twoSampleKs({std::nan("")}, {1.0}), InputError);
}

}  // namespace
}  // namespace phri
