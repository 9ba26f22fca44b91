// The `phri` Python module: phri's task files, kinematics, features, trajectory deformation and
// inference on numpy arrays, calling the same common/ code as the `phri` command line.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <phri/util/data_paths.hpp>
#include <phri/util/error.hpp>
#include "bindings.hpp"

namespace phri::python {

void checkWaypoints(const Eigen::MatrixXd& waypoints, int dof, const std::string& what) {
  if (waypoints.rows() < 1 || waypoints.cols() != dof) {
    throw InputError(what, "is " + std::to_string(waypoints.rows()) + "×" + std::to_string(waypoints.cols()) +
                               "; expected waypoints × " + std::to_string(dof) + " joints");
  }
  if (!waypoints.allFinite()) throw InputError(what, "has a number that is not finite");
}

}  // namespace phri::python

PYBIND11_MODULE(phri, m) {
  namespace py = pybind11;
  m.doc() = "phri: learning from physical corrections (Bobu et al., CoRL 2018) — tasks, kinematics, features, "
            "trajectory deformation and one push's inference on numpy arrays. Units: rad, s, m, N·m.";
  // Bad input (a wrong file, a wrong size) arrives as ValueError with phri's one-line message.
  py::register_exception<phri::InputError>(m, "InputError", PyExc_ValueError);
  m.def("data_path", &phri::dataPath, py::arg("relative"),
        "Absolute path of a shipped file (e.g. 'tasks/default.yaml') under phri's data directory: $PHRI_DATA_DIR, "
        "else the source tree of the build, else the install prefix's share/phri.");
  m.attr("__version__") = PHRI_VERSION;
  phri::python::bindKinematics(m);
  phri::python::bindTask(m);
  phri::python::bindInference(m);
}
