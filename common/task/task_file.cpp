#include <phri/task/task_file.hpp>

#include <phri/features/feature_registry.hpp>
#include <phri/formats/yaml_read.hpp>
#include <phri/util/error.hpp>

namespace phri {

Scene loadScene(const std::string& path) {
  const YamlContext root = loadYamlFile(path);
  if (!root.has("objects") || !root.node["objects"].IsSequence()) {
    throw InputError(path, "expected a list 'objects'");
  }
  Scene scene;
  const YamlContext objects = root.child("objects");
  for (size_t i = 0; i < objects.node.size(); ++i) {
    const YamlContext entry = objects.child(i);
    SceneObject object;
    object.name = readString(entry, "name");
    object.pose = readPose(entry, "pose");
    const std::string shape = readString(entry, "shape", "none");
    if (shape == "box") {
      object.shape = SceneObject::Shape::kBox;
      object.half_extents = readVector(entry, "half_extents", 3);
      if ((object.half_extents.array() <= 0.0).any()) throw InputError(entry.where + ": half_extents", "must be positive");
    } else if (shape == "cylinder") {
      object.shape = SceneObject::Shape::kCylinder;
      object.radius = readDouble(entry, "radius");
      object.length = readDouble(entry, "length");
      if (!(object.radius > 0.0) || !(object.length > 0.0)) throw InputError(entry.where, "radius and length must be positive");
    } else if (shape == "sphere") {
      object.shape = SceneObject::Shape::kSphere;
      object.radius = readDouble(entry, "radius");
      if (!(object.radius > 0.0)) throw InputError(entry.where + ": radius", "must be positive");
    } else if (shape != "none") {
      throw InputError(entry.where + ": shape", "unknown shape '" + shape + "' (box, cylinder, sphere, none)");
    }
    object.collision = readBool(entry, "collision", object.shape != SceneObject::Shape::kNone);
    if (scene.find(object.name)) throw InputError(entry.where, "duplicate object name '" + object.name + "'");
    scene.objects.push_back(object);
  }
  return scene;
}

void checkConfiguration(const Eigen::VectorXd& q, const RobotModel& robot, const std::string& what) {
  if (q.size() != robot.dof()) {
    throw InputError(what, "has " + std::to_string(q.size()) + " joint values; robot '" + robot.name() +
                               "' has " + std::to_string(robot.dof()) + " movable joints");
  }
  if (!q.allFinite()) throw InputError(what, "contains a non-finite joint value");
}

Task loadTask(const std::string& path) {
  const YamlContext root = loadYamlFile(path);
  if (!root.node.IsMap()) throw InputError(path, "expected a mapping at the top level");
  Task task;
  task.source = path;
  task.robot = std::make_shared<const RobotModel>(
      RobotModel::fromUrdfFile(resolvePath(readString(root, "robot"), path)));
  if (root.has("scene")) task.scene = loadScene(resolvePath(readString(root, "scene"), path));

  const YamlContext frame = root.child("feature_frame");
  if (!root.has("feature_frame")) throw InputError(path, "missing key 'feature_frame'");
  const std::string link = readString(frame, "link");
  task.frame.link = task.robot->findLink(link);
  if (task.frame.link < 0) throw InputError(frame.where + ": link", "robot has no link '" + link + "'");
  task.frame.offset = readPose(frame, "offset");

  if (!root.has("features") || !root.node["features"].IsSequence()) {
    throw InputError(path, "expected a list 'features'");
  }
  const YamlContext features = root.child("features");
  for (size_t i = 0; i < features.node.size(); ++i) {
    auto feature = makeFeature(features.child(i), task.scene);
    for (const auto& existing : task.features) {
      if (existing->name() == feature->name()) {
        throw InputError(features.child(i).where, "feature '" + feature->name() + "' listed twice");
      }
    }
    task.features.push_back(std::move(feature));
  }

  task.start = readVector(root, "start");
  checkConfiguration(task.start, *task.robot, path + ": start");
  if (root.has("goal")) {
    task.goal_joints = readVector(root, "goal");
    checkConfiguration(*task.goal_joints, *task.robot, path + ": goal");
  }
  if (root.has("goal_position")) task.goal_position = readVector(root, "goal_position", 3);
  if (!task.goal_joints && !task.goal_position) throw InputError(path, "needs 'goal' or 'goal_position'");

  task.duration = readDouble(root, "duration", task.duration);
  task.waypoint_spacing = readDouble(root, "waypoint_spacing", task.waypoint_spacing);
  if (!(task.duration > 0.0)) throw InputError(path + ": duration", "must be positive");
  if (!(task.waypoint_spacing > 0.0) || task.waypoint_spacing > task.duration) {
    throw InputError(path + ": waypoint_spacing", "must be positive and at most the duration");
  }
  if (root.has("deformation")) {
    const YamlContext deformation = root.child("deformation");
    task.deformation_window = readInt(deformation, "window", task.deformation_window);
    task.deformation_mu = readDouble(deformation, "mu", task.deformation_mu);
    if (task.deformation_window < 1) throw InputError(deformation.where + ": window", "must be at least 1");
    if (task.deformation_mu == 0.0) throw InputError(deformation.where + ": mu", "must be non-zero");
  }
  return task;
}

FeatureSet Task::featureSet() const { return FeatureSet(*robot, frame, features); }

int Task::findFeature(const std::string& name) const {
  for (size_t i = 0; i < features.size(); ++i) {
    if (features[i]->name() == name) return static_cast<int>(i);
  }
  return -1;
}

Trajectory Task::straightLine() const {
  if (!goal_joints) throw InputError(source, "a straight line needs a joint-space 'goal'");
  return Trajectory::straightLine(start, *goal_joints, duration, waypoint_spacing, robot->movableJointNames());
}

}  // namespace phri
