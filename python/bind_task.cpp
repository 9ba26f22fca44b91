// Task files and their features: Φ(ξ) and dΦ/dξ of waypoints.
#include <memory>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <phri/task/task_file.hpp>
#include <phri/trajectory/deformation.hpp>
#include <phri/util/error.hpp>
#include "bindings.hpp"

namespace phri::python {
namespace {

/// A FeatureSet with the robot it refers to kept alive.
struct Features {
  std::shared_ptr<const RobotModel> robot;
  FeatureSet set;
};

}  // namespace

void bindTask(py::module_& m) {
  py::class_<Features>(m, "FeatureSet", "Features of a task sharing its robot and feature frame.")
      .def_property_readonly("names", [](const Features& f) { return f.set.names(); })
      .def_property_readonly("learnable_names", [](const Features& f) { return f.set.learnableNames(); },
                             "the features whose weights are learned (all but efficiency)")
      .def(
          "evaluate",
          [](Features& f, const Eigen::MatrixXd& waypoints) {
            checkWaypoints(waypoints, f.robot->dof(), "waypoints");
            return Eigen::VectorXd(f.set.evaluate(waypoints));
          },
          py::arg("waypoints"), "Φ(ξ), one value per feature (names order), for waypoints × joints (rad)")
      .def(
          "evaluate_with_gradients",
          [](Features& f, const Eigen::MatrixXd& waypoints) {
            checkWaypoints(waypoints, f.robot->dof(), "waypoints");
            std::vector<Eigen::MatrixXd> gradients;
            Eigen::VectorXd values = f.set.evaluate(waypoints, gradients);
            return py::make_tuple(values, gradients);
          },
          py::arg("waypoints"), "(Φ(ξ), [dΦ_i/dξ, waypoints × joints, per feature])");

  py::class_<Task, std::shared_ptr<Task>>(m, "Task", "A task file: robot, scene, features, start and goal, timing.")
      .def(py::init([](const std::string& path) { return std::make_shared<Task>(loadTask(path)); }), py::arg("path"))
      .def_readonly("source", &Task::source)
      .def_property_readonly("robot", [](const Task& t) { return std::const_pointer_cast<RobotModel>(t.robot); },
                             "the task's Robot (shared, read only)")
      .def_readonly("start", &Task::start, "rad")
      .def_readonly("goal_joints", &Task::goal_joints, "rad, or None")
      .def_readonly("goal_position", &Task::goal_position, "m (the feature frame's origin), or None")
      .def_readonly("duration", &Task::duration, "s")
      .def_readonly("waypoint_spacing", &Task::waypoint_spacing, "s")
      .def_readonly("deformation_window", &Task::deformation_window)
      .def_readonly("deformation_mu", &Task::deformation_mu)
      .def_property_readonly("feature_names", [](const Task& t) { return t.featureSet().names(); })
      .def_property_readonly("feature_frame",
                             [](const Task& t) {
                               return py::make_tuple(t.robot->link(t.frame.link).name, Eigen::Matrix4d(t.frame.offset.matrix()));
                             },
                             "(link, 4×4 offset in the link)")
      .def_property_readonly("scene",
                             [](const Task& t) {
                               py::list objects;
                               for (const SceneObject& o : t.scene.objects) {
                                 py::dict d;
                                 d["name"] = o.name;
                                 d["shape"] = shapeName(o.shape);
                                 d["pose"] = Eigen::Matrix4d(o.pose.matrix());
                                 d["half_extents"] = Eigen::Vector3d(o.half_extents);
                                 d["radius"] = o.radius;
                                 d["length"] = o.length;
                                 d["collision"] = o.collision;
                                 objects.append(d);
                               }
                               return objects;
                             },
                             "scene objects as dicts: name, shape, pose (4×4, m), half_extents, radius, length, collision")
      .def(
          "feature_set",
          [](const Task& t, const std::vector<std::string>& names) {
            FeatureSet all = t.featureSet();
            return Features{t.robot, names.empty() ? all : all.subset(names)};
          },
          py::arg("names") = std::vector<std::string>{}, "the task's features (all, or those named, in that order)")
      .def("straight_line", &Task::straightLine, "the straight joint-space line from start to goal at the task's timing")
      .def("deformation", [](const Task& t) { return TrajectoryDeformation(t.deformation_window, t.deformation_mu); },
           "the task's trajectory deformation (its window and μ)");
  m.def("load_task", [](const std::string& path) { return std::make_shared<Task>(loadTask(path)); }, py::arg("path"),
        "Loads a task file and everything it names.");
}

}  // namespace phri::python
