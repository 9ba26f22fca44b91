// Arrival at the goal: held still there, malformed samples ignored.
#include <gtest/gtest.h>

#include <cmath>

#include <phri/evaluation/arrival_detector.hpp>
#include <phri/util/error.hpp>
#include "arm_status_support.hpp"

namespace phri {
namespace {

using test::sample;

TEST(ArrivalDetector, ArrivesOnlyAfterHoldingStillAtTheGoal) {
  const Eigen::VectorXd goal = Eigen::VectorXd::Constant(3, 1.0);
  ArrivalDetector arrival(goal, {0.02, 0.02, 0.5});
  EXPECT_FALSE(arrival.observe(sample(0, Eigen::VectorXd::Zero(3))));
  EXPECT_FALSE(arrival.observe(sample(100'000, goal, 0.5)));       // at the goal but moving
  EXPECT_FALSE(arrival.observe(sample(200'000, goal)));            // still: the hold starts
  EXPECT_FALSE(arrival.observe(sample(600'000, goal.array() + 0.05)));  // drifts off: restarts
  EXPECT_FALSE(arrival.observe(sample(700'000, goal)));
  EXPECT_FALSE(arrival.observe(sample(1'100'000, goal)));
  EXPECT_TRUE(arrival.observe(sample(1'200'000, goal)));
  EXPECT_EQ(arrival.arrivalUtime(), 1'200'000);
}

TEST(ArrivalDetector, IgnoresMalformedAndOutOfOrderSamples) {
  const Eigen::VectorXd goal = Eigen::VectorXd::Zero(2);
  ArrivalDetector arrival(goal, {0.02, 0.02, 0.1});
  EXPECT_FALSE(arrival.observe(sample(1'000'000, goal)));
  EXPECT_FALSE(arrival.observe(sample(500'000, goal)));  // older: would complete the hold
  EXPECT_FALSE(arrival.observe(sample(2'000'000, Eigen::VectorXd::Zero(3))));  // wrong size
  ArmStatus nan = sample(2'000'000, goal);
  nan.q[0] = std::nan("");
  EXPECT_FALSE(arrival.observe(nan));
  EXPECT_TRUE(arrival.observe(sample(1'100'000, goal)));
  EXPECT_THROW(ArrivalDetector(Eigen::VectorXd::Constant(2, std::nan(""))), InputError);
  EXPECT_THROW(ArrivalDetector(goal, {0.0, 0.02, 0.5}), InputError);
}

}  // namespace
}  // namespace phri
