// The task file: the paper's task, and one-line errors naming file and key.
#include <gtest/gtest.h>

#include <cmath>

#include <fstream>
#include <iterator>

#include <phri/features/trajectory_kinematics.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

TEST(TaskFile, DefaultTaskIsThePapersTask) {
  const Task task = loadTask(test::defaultTask());
  EXPECT_EQ(task.robot->dof(), 7);
  EXPECT_EQ(task.features.size(), 6u);
  EXPECT_TRUE(task.goal_joints.has_value());
  EXPECT_EQ(task.straightLine().numWaypoints(), 41);
  EXPECT_EQ(task.deformation_window, 5);
  EXPECT_DOUBLE_EQ(task.deformation_mu, -0.01);
  ASSERT_NE(task.scene.find("table"), nullptr);
  EXPECT_TRUE(task.scene.find("table")->collision);
}

std::string taskWith(const std::string& replace, const std::string& with) {
  std::ifstream file(test::defaultTask());
  std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const size_t at = text.find(replace);
  EXPECT_NE(at, std::string::npos) << replace;
  text.replace(at, replace.size(), with);
  // Keep relative paths valid from the temp dir.
  const std::string deploy = test::sourcePath("deploy");
  for (const std::string rel : {"../robots/", "../scenes/"}) {
    const size_t p = text.find(rel);
    if (p != std::string::npos) text.replace(p, 3, deploy + "/");
  }
  return text;
}

void expectTaskError(const std::string& text, const std::string& fragment) {
  test::TempDir dir;
  const std::string path = dir.file("task.yaml", text);
  try {
    loadTask(path);
    FAIL() << "expected an error containing '" << fragment << "'";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(TaskFile, BadTasksGiveOneLineNamingFileAndKey) {
  expectTaskError(taskWith("start: [1.8186, 2.6459, 0.0663, 1.7767, 3.9130, 3.7856, 5.4245]", "start: [1, 2, 3]"),
                  "start: has 3 joint values");
  expectTaskError(taskWith("goal: [3.6792,", "goal: [.nan,"), "goal[0]: must be finite");
  expectTaskError(taskWith("{name: origin}", "{name: elbow}"), "unknown feature 'elbow'");
  expectTaskError(taskWith("link: j2s7s300_link_7", "link: link_nine"), "robot has no link 'link_nine'");
  expectTaskError(taskWith("{name: laptop, object: laptop, radius: 0.4", "{name: laptop, object: sofa, radius: 0.4"),
                  "scene has no object named 'sofa'");
  expectTaskError(taskWith("duration: 20.0", "duration: [oops"), "malformed YAML");
  expectTaskError(taskWith("{name: table}", "{name: table}\n  - {name: table}"), "listed twice");
  expectTaskError(taskWith("{name: cup, offset: 1.5}", "{name: cup, form: tilted}"), "cup form 'tilted' is neither");
  expectTaskError(taskWith("{name: cup, offset: 1.5}", "{name: cup, form: upright, offset: 1.5}"),
                  "offset: applies to the cup's pitch form only");
}

// The smooth cup task is the study's task in every respect but the cup's form.
TEST(TaskFile, TheUprightCupStudyDiffersFromTheStudyInTheCupsFormAlone) {
  const Task study = loadTask(test::sourcePath("deploy/tasks/study.yaml"));
  const Task upright = loadTask(test::sourcePath("deploy/tasks/study_upright_cup.yaml"));
  EXPECT_EQ(upright.straightLine().waypoints, study.straightLine().waypoints);
  ASSERT_EQ(upright.featureSet().names(), study.featureSet().names());
  const Eigen::MatrixXd w = study.straightLine().waypoints;
  const Eigen::VectorXd a = study.featureSet().evaluate(w), b = upright.featureSet().evaluate(w);
  const int cup = study.featureSet().find("cup");
  for (int f = 0; f < a.size(); ++f) {
    if (f != cup) EXPECT_EQ(a[f], b[f]) << study.featureSet().names()[f];
  }
  // 1 − R₂₀ = 1 + sin(pitch) at every waypoint (Φ sums waypoints 1..40).
  TrajectoryKinematics kinematics(*study.robot, study.frame);
  double expected = 0.0;
  for (int t = 1; t < w.rows(); ++t) {
    const Eigen::Matrix3d r = kinematics.at(w.row(t).transpose(), false).rotation;
    expected += 1.0 + std::sin(std::atan2(-r(2, 0), std::hypot(r(2, 1), r(2, 2))));
  }
  EXPECT_NEAR(b[cup], expected, 1e-9);
}

TEST(TaskFile, MissingFileIsNamed) {
  try {
    loadTask("/nonexistent/task.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/task.yaml: no such file");
  }
}

}  // namespace
}  // namespace phri
