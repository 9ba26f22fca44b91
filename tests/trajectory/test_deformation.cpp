// The trajectory deformation of a push.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <phri/trajectory/deformation.hpp>
#include <phri/util/error.hpp>
#include "trajectory_support.hpp"

namespace phri {
namespace {

using test::line7;

TEST(Deformation, ShapeIsTheFirstColumnOfRInverseWithNormSqrtN) {
  const TrajectoryDeformation deformation(5, -0.01);
  const Eigen::VectorXd& h = deformation.shape();
  ASSERT_EQ(h.size(), 5);
  EXPECT_NEAR(h.norm(), std::sqrt(5.0), 1e-14);
  // R·H must be a multiple of e1: R = AᵀA with A the 7×5 second-difference matrix.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(7, 5);
  for (int i = 0; i < 5; ++i) { a(i, i) = 1; a(i + 1, i) = -2; a(i + 2, i) = 1; }
  const Eigen::VectorXd rh = a.transpose() * a * h;
  EXPECT_GT(rh[0], 0.0);
  EXPECT_LT(rh.tail(4).norm(), 1e-12);
  // Every moved waypoint goes the way of the push.
  EXPECT_GT(h.minCoeff(), 0.0);
}

TEST(Deformation, ZeroPushChangesNothing) {
  const TrajectoryDeformation deformation(5, -0.01);
  const Trajectory t = line7();
  const auto deformed = deformation.deform(t, 4.1, Eigen::VectorXd::Zero(7));
  ASSERT_TRUE(deformed);
  EXPECT_EQ((deformed->waypoints - t.waypoints).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Deformation, PushOnOneJointMovesOnlyThatJointInTheShapeOfH) {
  const TrajectoryDeformation deformation(5, -0.01);
  const Trajectory t = line7();
  Eigen::VectorXd u = Eigen::VectorXd::Zero(7);
  u[3] = 2.5;
  const auto deformed = deformation.deform(t, 4.1, u);  // first waypoint after 4.1 s is index 9
  ASSERT_TRUE(deformed);
  const Eigen::MatrixXd change = deformed->waypoints - t.waypoints;
  for (int j = 0; j < 7; ++j) {
    if (j != 3) EXPECT_EQ(change.col(j).cwiseAbs().maxCoeff(), 0.0) << "joint " << j;
  }
  EXPECT_EQ(change.col(3).head(9).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(change.col(3).tail(41 - 14).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT((change.col(3).segment(9, 5) - (-0.01 * 2.5) * deformation.shape()).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Deformation, WindowStartsAtTheFirstWaypointAfterThePush) {
  const TrajectoryDeformation deformation(5, -0.01);
  const Trajectory t = line7();
  EXPECT_EQ(deformation.windowStart(t, 4.0979), 9);
  EXPECT_EQ(deformation.windowStart(t, 4.0), 9);  // a push exactly at a waypoint moves the next ones
  EXPECT_EQ(deformation.windowStart(t, 0.0), 1);  // the start (current state) never moves
  EXPECT_EQ(deformation.windowStart(t, 17.9), 36);  // waypoints 36..40: still fits
}

TEST(Deformation, TooCloseToTheEndDeformsNothing) {
  const TrajectoryDeformation deformation(5, -0.01);
  const Trajectory t = line7();
  EXPECT_FALSE(deformation.windowStart(t, 18.0));  // waypoints 37..40: only four left
  EXPECT_FALSE(deformation.deform(t, 19.9, Eigen::VectorXd::Ones(7)));
}

TEST(Deformation, RejectsAPushOfTheWrongSize) {
  const TrajectoryDeformation deformation(5, -0.01);
  EXPECT_THROW(deformation.deform(line7(), 4.0, Eigen::VectorXd::Ones(6)), InputError);
}

}  // namespace
}  // namespace phri
