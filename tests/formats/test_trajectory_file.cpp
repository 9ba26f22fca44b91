// Trajectory files: exact round trip, malformed files refused.
#include <gtest/gtest.h>

#include <phri/formats/trajectory_file.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

TEST(TrajectoryFile, RoundTripsExactly) {
  const Task task = loadTask(test::defaultTask());
  const Trajectory line = task.straightLine();
  test::TempDir dir;
  const std::string path = dir.path("traj.json");
  writeTrajectoryFile(line, path);
  const Trajectory back = readTrajectoryFile(path);
  EXPECT_EQ(back.joint_names, line.joint_names);
  EXPECT_EQ((back.waypoints - line.waypoints).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((back.times - line.times).cwiseAbs().maxCoeff(), 0.0);
}

TEST(TrajectoryFile, MalformedFilesAreRejected) {
  test::TempDir dir;
  EXPECT_THROW(readTrajectoryFile(dir.file("a.json", "{\"times\": [0, 1], \"waypoints\": [[1, 2], [3]]}")), InputError);
  EXPECT_THROW(readTrajectoryFile(dir.file("b.json", "{\"times\": [0, 1], \"waypoints\": [[1, 2], [3, null]]}")), InputError);
  EXPECT_THROW(readTrajectoryFile(dir.file("c.json", "{\"times\": [0, 1]")), InputError);
  EXPECT_THROW(readTrajectoryFile(dir.file("d.json", "{\"times\": [0], \"waypoints\": [[1, 2]]}")), InputError);
}

}  // namespace
}  // namespace phri
