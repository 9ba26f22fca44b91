// The study's metrics.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include <phri/experiment/metrics.hpp>
#include <phri/util/error.hpp>

namespace phri {
namespace {

TEST(ExperimentMetrics, RegretCountsOnlyTheMarkedFeaturesAndTheCostUsesThetaStar) {
  const Eigen::Vector3d theta_star(1, 1, 0), ideal(2, 5, 1), actual(3, 3, 10);
  const StudyRegret r = studyRegret(theta_star, ideal, actual, {false, true, true});
  EXPECT_DOUBLE_EQ(r.features, 2.0 + 9.0);
  EXPECT_DOUBLE_EQ(r.cost, (3 + 3) - (2 + 5));
  EXPECT_THROW(studyRegret(theta_star, ideal, actual, {true}), InputError);
}

}  // namespace
}  // namespace phri
