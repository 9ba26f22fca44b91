// The scaled χ² distribution and its maximum-likelihood fit.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include <phri/inference/chi_squared.hpp>

namespace phri {
namespace {

TEST(ChiSquaredFit, RecoversDfAndScaleWithin5PercentFrom5000Samples) {
  std::mt19937 rng(5);
  for (const auto& [df, scale] : std::vector<std::pair<double, double>>{{1.837, 0.1506}, {2.8, 0.4213}, {5.046, 0.25}}) {
    std::chi_squared_distribution<double> chi2(df);
    std::vector<double> samples(5000);
    for (double& x : samples) x = scale * chi2(rng);
    const ChiSquaredFit fit = fitChiSquared(samples);
    EXPECT_NEAR(fit.distribution.df, df, 0.05 * df);
    EXPECT_NEAR(fit.distribution.scale, scale, 0.05 * scale);
    EXPECT_LT(fit.ks_statistic, 0.03);
  }
}

TEST(ChiSquared, CdfMatchesKnownValues) {
  // χ²(2) has CDF 1 − e^{−x/2}; χ²(1) at 3.841459 is 0.95.
  EXPECT_NEAR((ChiSquared{2.0, 1.0}).cdf(3.0), 1 - std::exp(-1.5), 1e-14);
  EXPECT_NEAR((ChiSquared{1.0, 1.0}).cdf(3.841458820694124), 0.95, 1e-12);
  EXPECT_NEAR((ChiSquared{4.0, 2.0}).cdf(2.0 * 9.487729036781154), 0.95, 1e-12);
}

}  // namespace
}  // namespace phri
