#pragma once
/// @file
/// The robot's surroundings: named objects with a pose and a primitive shape.

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace phri {

struct SceneObject {
  enum class Shape { kBox, kCylinder, kSphere, kNone };
  std::string name;
  Shape shape = Shape::kNone;                             ///< kNone: a point of interest only
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< world from object
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  ///< box, m
  double radius = 0.0;                                     ///< cylinder, sphere, m
  double length = 0.0;                                     ///< cylinder along its z, m
  bool collision = false;  ///< the planner must keep the arm clear of it
};

/// The task file's word for `shape` ("box", "cylinder", "sphere"; "none" for a point).
inline const char* shapeName(SceneObject::Shape shape) {
  switch (shape) {
    case SceneObject::Shape::kBox: return "box";
    case SceneObject::Shape::kCylinder: return "cylinder";
    case SceneObject::Shape::kSphere: return "sphere";
    case SceneObject::Shape::kNone: break;
  }
  return "none";
}

struct Scene {
  std::vector<SceneObject> objects;
  /// The object called `name`, or nullptr.
  const SceneObject* find(const std::string& name) const {
    for (const auto& object : objects) {
      if (object.name == name) return &object;
    }
    return nullptr;
  }
};

}  // namespace phri
