#pragma once
/// @file
/// Task files (YAML): the robot, its scene, the features of its objective, start and goal,
/// timing and the deformation parameters. deploy/tasks/default.yaml is the paper's task.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <phri/features/feature_set.hpp>
#include <phri/robot/robot_model.hpp>
#include <phri/robot/scene.hpp>
#include <phri/trajectory/trajectory.hpp>

namespace phri {

struct Task {
  std::string source;                       ///< the task file
  std::shared_ptr<const RobotModel> robot;  ///< from `robot:` (URDF path, relative to the task)
  Scene scene;                              ///< from `scene:` (YAML path, relative to the task)
  FeatureFrame frame;                       ///< from `feature_frame: {link, offset}`
  std::vector<std::shared_ptr<const Feature>> features;  ///< from `features:`, in order
  Eigen::VectorXd start;                    ///< rad, size dof
  std::optional<Eigen::VectorXd> goal_joints;   ///< `goal:`, rad
  std::optional<Eigen::Vector3d> goal_position; ///< `goal_position:`, m, feature frame origin
  double duration = 20.0;                   ///< s
  double waypoint_spacing = 0.5;            ///< s
  int deformation_window = 5;               ///< n
  double deformation_mu = -0.01;            ///< μ

  /// All the task's features, sharing the task's robot and frame.
  FeatureSet featureSet() const;
  /// Index of the feature called `name` in `features`, or -1.
  int findFeature(const std::string& name) const;
  /// The straight joint-space line from start to goal_joints at the task's timing.
  Trajectory straightLine() const;
};

/// Loads a task file and everything it names. Throws InputError naming the file and key.
Task loadTask(const std::string& path);

/// Loads a scene file: `objects:` each {name, shape: box|cylinder|sphere|none, pose: {xyz, rpy},
/// half_extents | radius (+ length), collision: bool}.
Scene loadScene(const std::string& path);

/// Checks a configuration's size and finiteness against a robot; `what` names it in errors.
void checkConfiguration(const Eigen::VectorXd& q, const RobotModel& robot, const std::string& what);

}  // namespace phri
