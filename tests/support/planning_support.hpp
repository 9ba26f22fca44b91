#pragma once
// Helpers shared by the tests of common/planning and of `phri plan`: vectors written inline,
// the paper's start and goal, configurations near and inside the table, task files on the
// table scene.
#include <Eigen/Core>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <string>

#include "test_support.hpp"

namespace phri::test {

inline Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<int>(values.size()));
  int i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

inline std::string list(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (int i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}

inline const Eigen::VectorXd kStart = vec({1.8186, 2.6459, 0.0663, 1.7767, 3.9130, 3.7856, 5.4245});
inline const Eigen::VectorXd kGoal = vec({3.6792, 1.7733, 0.2094, 2.0019, 3.8781, 4.2953, 5.6200});
// Found by a seeded search of the table scene: both ends clear, the joint-space line between
// them takes link 7 about 9 cm into the table.
inline const Eigen::VectorXd kLowA = vec({0.5629, 1.6400, 3.7486, 3.4258, 4.2473, 3.9402, 4.7863});
inline const Eigen::VectorXd kLowB = vec({1.7163, 1.2321, 4.8956, 1.9440, 5.4667, 4.3254, 5.8276});
// Link 7 about 10 cm inside the table.
inline const Eigen::VectorXd kInTable = vec({5.4959, 5.0660, 3.9387, 5.4168, 3.5099, 2.3650, 5.3467});

/// A task file in `dir`: the JACO and the table scene plus `extra_objects` (YAML list items).
inline std::string writeTask(const test::TempDir& dir, const Eigen::VectorXd& start, const std::string& goal_line,
                             const std::string& extra_objects = "", const std::string& planner = "",
                             double duration = 10.0, double spacing = 1.0) {
  std::ifstream scene_in(test::sourcePath("deploy/scenes/table.yaml"));
  std::string scene((std::istreambuf_iterator<char>(scene_in)), std::istreambuf_iterator<char>());
  const std::string scene_path = dir.file("scene.yaml", scene + extra_objects);
  std::string task = "robot: " + test::jacoUrdf() + "\nscene: " + scene_path +
                     "\nfeature_frame: {link: j2s7s300_link_7}\n"
                     "features:\n  - {name: efficiency}\n  - {name: table}\n  - {name: cup, offset: 1.5}\n"
                     "start: " + list(start) + "\n" + goal_line + "\nduration: " + std::to_string(duration) +
                     "\nwaypoint_spacing: " + std::to_string(spacing) + "\n";
  if (!planner.empty()) task += "planner:\n" + planner;
  return dir.file("task.yaml", task);
}

}  // namespace phri::test
