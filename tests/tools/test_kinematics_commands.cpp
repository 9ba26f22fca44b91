// Black-box tests of the phri command-line tool: JSON out, one-line errors, exit code 2.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <phri/formats/trajectory_file.hpp>
#include <phri/robot/forward_kinematics.hpp>
#include <phri/task/task_file.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

const char* kStart = "1.8186,2.6459,0.0663,1.7767,3.9130,3.7856,5.4245";

TEST(Cli, FkPrintsEveryLinkPoseAsTheLibraryComputesIt) {
  const auto result = test::runCli("fk --robot " + test::jacoUrdf() + " --q " + kStart);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto json = nlohmann::json::parse(result.out);
  const RobotModel robot = RobotModel::fromUrdfFile(test::jacoUrdf());
  ASSERT_EQ(json["links"].size(), static_cast<size_t>(robot.numLinks()));
  ForwardKinematics fk(robot);
  fk.update((Eigen::VectorXd(7) << 1.8186, 2.6459, 0.0663, 1.7767, 3.9130, 3.7856, 5.4245).finished());
  const int link7 = robot.linkIndex("j2s7s300_link_7");
  const auto& p = json["links"]["j2s7s300_link_7"]["position"];
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(p[i].get<double>(), fk.linkPose(link7).translation()[i]);
  const auto& r = json["links"]["j2s7s300_link_7"]["rotation"];
  EXPECT_DOUBLE_EQ(r[1][2].get<double>(), fk.linkPose(link7).linear()(1, 2));
}

TEST(Cli, FkOneLink) {
  const auto result = test::runCli("fk --robot " + test::planarUrdf() + " --q 0,0,0.1 --link tool");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto json = nlohmann::json::parse(result.out);
  ASSERT_EQ(json["links"].size(), 1u);
  EXPECT_NEAR(json["links"]["tool"]["position"][0].get<double>(), 1.1, 1e-12);
}

TEST(Cli, FeaturesOfAStraightLine) {
  test::TempDir dir;
  const Task task = loadTask(test::defaultTask());
  const std::string path = dir.path("line.json");
  writeTrajectoryFile(task.straightLine(), path);
  const auto result = test::runCli("features --task " + test::defaultTask() + " --trajectory " + path);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto json = nlohmann::json::parse(result.out);
  FeatureSet features = task.featureSet();
  const Eigen::VectorXd expected = features.evaluate(task.straightLine().waypoints);
  for (int i = 0; i < features.size(); ++i) {
    EXPECT_DOUBLE_EQ(json["features"][features.feature(i).name()].get<double>(), expected[i]);
  }
}

TEST(Cli, BadInputGivesOneLineAndExitCode2) {
  test::TempDir dir;
  const std::string robot = test::jacoUrdf();
  test::expectOneLineError(test::runCli("fk --robot /nonexistent.urdf --q 1"), "/nonexistent.urdf: cannot open URDF file");
  test::expectOneLineError(test::runCli("fk --robot " + dir.file("bad.urdf", "<robot name='x'><link") + " --q 1"),
                     "malformed URDF");
  test::expectOneLineError(test::runCli("fk --robot " + robot + " --q 1,2,3"), "--q: has 3 joint values");
  test::expectOneLineError(test::runCli("fk --robot " + robot + " --q 1,2,nan,4,5,6,7"), "--q: 'nan' is not finite");
  test::expectOneLineError(test::runCli("fk --robot " + robot + " --q 1,2,x,4,5,6,7"), "--q: 'x' is not a number");
  test::expectOneLineError(test::runCli("fk --robot " + robot + " --q " + kStart + " --link elbow"), "no link 'elbow'");
  test::expectOneLineError(test::runCli("fk --q 1"), "--robot is required");
  test::expectOneLineError(test::runCli("features --task " + test::defaultTask() + " --trajectory " +
                                  dir.file("t.json", "{\"times\": [0, 1], \"waypoints\": [[1,2,3],[1,2,3]]}")),
                     "waypoints have 3 joints");
  test::expectOneLineError(test::runCli("features --task " + test::defaultTask() + " --trajectory " + dir.file("u.json", "{oops")),
                     "malformed JSON");
  test::expectOneLineError(test::runCli("features --task " + dir.file("task.yaml", "robot: [") + " --trajectory x.json"),
                     "malformed YAML");
  test::expectOneLineError(test::runCli("frobnicate"), "command line");
}

}  // namespace
}  // namespace phri
