// Robot (URDF and forward kinematics), Trajectory and TrajectoryDeformation.
#include <memory>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <phri/formats/trajectory_file.hpp>
#include <phri/robot/forward_kinematics.hpp>
#include <phri/robot/robot_model.hpp>
#include <phri/task/task_file.hpp>
#include <phri/trajectory/deformation.hpp>
#include <phri/util/error.hpp>
#include "bindings.hpp"

namespace phri::python {
namespace {

Eigen::Matrix4d matrix(const Eigen::Isometry3d& pose) { return pose.matrix(); }

Trajectory makeTrajectory(const Eigen::VectorXd& times, const Eigen::MatrixXd& waypoints) {
  Trajectory t;
  t.times = times;
  t.waypoints = waypoints;
  t.validate("Trajectory");
  return t;
}

}  // namespace

void bindKinematics(py::module_& m) {
  py::class_<RobotModel, std::shared_ptr<RobotModel>>(m, "Robot", "A robot from its URDF: links, movable joints and forward kinematics.")
      .def(py::init([](const std::string& path) { return std::make_shared<RobotModel>(RobotModel::fromUrdfFile(path)); }),
           py::arg("urdf"), "Loads a URDF file.")
      .def_property_readonly("name", &RobotModel::name)
      .def_property_readonly("dof", &RobotModel::dof, "number of movable joints")
      .def_property_readonly("joint_names", &RobotModel::movableJointNames, "movable joints in chain order (the order of q)")
      .def_property_readonly("link_names",
                             [](const RobotModel& r) {
                               std::vector<std::string> names;
                               for (const Link& l : r.links()) names.push_back(l.name);
                               return names;
                             })
      .def(
          "fk",
          [](const RobotModel& r, const Eigen::VectorXd& q, const std::string& link) -> py::object {
            checkConfiguration(q, r, "q");
            ForwardKinematics fk(r);
            fk.update(q);
            if (!link.empty()) {
              const int index = r.findLink(link);
              if (index < 0) throw InputError("link", "robot '" + r.name() + "' has no link '" + link + "'");
              return py::cast(matrix(fk.linkPose(index)));
            }
            py::dict poses;
            for (int l = 0; l < r.numLinks(); ++l) poses[py::str(r.link(l).name)] = matrix(fk.linkPose(l));
            return std::move(poses);
          },
          py::arg("q"), py::arg("link") = "",
          "World pose (4×4 homogeneous, m) of `link` at joint values q (rad, chain order), or a dict of every link's "
          "pose when no link is given — the numbers of `phri fk`.");

  py::class_<Trajectory>(m, "Trajectory", "Waypoints (rows, rad) at strictly increasing times (s), linear in between.")
      .def(py::init(&makeTrajectory), py::arg("times"), py::arg("waypoints"))
      .def_static("read", &readTrajectoryFile, py::arg("path"), "Reads a trajectory JSON file (as `phri line` writes).")
      .def("write", [](const Trajectory& t, const std::string& path) { writeTrajectoryFile(t, path); }, py::arg("path"))
      .def_readonly("times", &Trajectory::times)
      .def_readonly("waypoints", &Trajectory::waypoints)
      .def_property_readonly("dof", &Trajectory::dof)
      .def_property_readonly("duration", &Trajectory::duration, "s")
      .def("position_at", &Trajectory::positionAt, py::arg("t"), "joint values at time t (s), held at the ends");
  py::class_<TrajectoryDeformation>(m, "Deformation",
                                    "ξ_H = ξ_R + μ·H·u_H over the n waypoints after a push (Bobu et al. 2018, Method).")
      .def(py::init([](int window, double mu) {
             if (window < 1) throw InputError("window", "must be at least 1, got " + std::to_string(window));
             return TrajectoryDeformation(window, mu);
           }),
           py::arg("window"), py::arg("mu"))
      .def_property_readonly("window", &TrajectoryDeformation::window)
      .def_property_readonly("mu", &TrajectoryDeformation::mu)
      .def_property_readonly("shape", &TrajectoryDeformation::shape, "H, length n, ‖H‖ = √n")
      .def("window_start", &TrajectoryDeformation::windowStart, py::arg("trajectory"), py::arg("t"),
           "first deformed waypoint for a push at time t (s); None when fewer than n waypoints remain")
      .def(
          "deform",
          [](const TrajectoryDeformation& d, const Trajectory& trajectory, double t, const Eigen::VectorXd& u) {
            if (u.size() != trajectory.dof()) {
              throw InputError("u", "has " + std::to_string(u.size()) + " torques for a " + std::to_string(trajectory.dof()) +
                                        "-joint trajectory");
            }
            if (!u.allFinite() || !std::isfinite(t)) throw InputError("u", "the push and its time must be finite");
            return d.deform(trajectory, t, u);
          },
          py::arg("trajectory"), py::arg("t"), py::arg("u"),
          "the deformed trajectory ξ_H for a push u (N·m) at time t (s); None near the end");
}

}  // namespace phri::python
