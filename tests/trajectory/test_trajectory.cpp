// Trajectories: straight lines, interpolation, validation.
#include <gtest/gtest.h>

#include <cmath>

#include <phri/trajectory/trajectory.hpp>
#include <phri/util/error.hpp>
#include "trajectory_support.hpp"

namespace phri {
namespace {

using test::line7;

TEST(Trajectory, StraightLineHas41WaypointsAndInterpolatesLinearly) {
  const Trajectory t = line7();
  ASSERT_EQ(t.numWaypoints(), 41);
  EXPECT_DOUBLE_EQ(t.times[40], 20.0);
  EXPECT_LT((t.positionAt(5.25) - 0.5 * (t.waypoints.row(10) + t.waypoints.row(11)).transpose()).norm(), 1e-12);
  EXPECT_LT((t.positionAt(-1.0) - t.waypoints.row(0).transpose()).norm(), 1e-15);
  EXPECT_LT((t.positionAt(25.0) - t.waypoints.row(40).transpose()).norm(), 1e-15);
  EXPECT_LT((t.velocityAt(3.1) - (t.waypoints.row(7) - t.waypoints.row(6)).transpose() / 0.5).norm(), 1e-12);
}

TEST(Trajectory, ValidateNamesTheProblem) {
  Trajectory t = line7();
  t.times[3] = t.times[2];
  EXPECT_THROW(t.validate("traj.json"), InputError);
  t = line7();
  t.waypoints(4, 2) = std::nan("");
  try {
    t.validate("traj.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "traj.json: non-finite waypoint value");
  }
}

}  // namespace
}  // namespace phri
