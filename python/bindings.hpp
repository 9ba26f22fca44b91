#pragma once
// The parts of the `phri` Python module, one function per file; module.cpp calls them in order.
#include <Eigen/Core>
#include <pybind11/pybind11.h>
#include <string>

namespace phri::python {

namespace py = pybind11;

/// Robot (URDF, FK), Trajectory, TrajectoryDeformation.
void bindKinematics(py::module_& m);
/// Task (load_task) and its FeatureSet (values and gradients).
void bindTask(py::module_& m);
/// InferenceConfig, RelevanceModel, infer (one push), fit_relevance, score_recorded.
void bindInference(py::module_& m);

/// Throws InputError naming `what` unless `waypoints` is rows ≥ 1 × `dof`, every number finite.
void checkWaypoints(const Eigen::MatrixXd& waypoints, int dof, const std::string& what);

}  // namespace phri::python
