#include <phri/trajectory/deformation.hpp>

#include <Eigen/Cholesky>
#include <cmath>

#include <phri/util/error.hpp>

namespace phri {

TrajectoryDeformation::TrajectoryDeformation(int window, double mu) : mu_(mu) {
  if (window < 1) throw InputError("deformation window", "must be at least 1 waypoint");
  if (!std::isfinite(mu) || mu == 0.0) throw InputError("deformation mu", "must be finite and non-zero");
  const int n = window;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n + 2, n);
  for (int i = 0; i < n; ++i) {
    a(i, i) = 1.0;
    a(i + 1, i) = -2.0;
    a(i + 2, i) = 1.0;
  }
  const Eigen::MatrixXd r = a.transpose() * a;
  const Eigen::VectorXd first_column = r.llt().solve(Eigen::VectorXd::Unit(n, 0));
  shape_ = first_column * (std::sqrt(static_cast<double>(n)) / first_column.norm());
}

std::optional<int> TrajectoryDeformation::windowStart(const Trajectory& trajectory, double t) const {
  const int start = trajectory.firstWaypointAfter(t);
  if (start + window() > trajectory.numWaypoints()) return std::nullopt;
  return start;
}

void TrajectoryDeformation::apply(Eigen::MatrixXd& waypoints, int start, const Eigen::VectorXd& u) const {
  waypoints.middleRows(start, window()).noalias() += mu_ * shape_ * u.transpose();
}

std::optional<Trajectory> TrajectoryDeformation::deform(const Trajectory& trajectory, double t,
                                                        const Eigen::VectorXd& u) const {
  if (u.size() != trajectory.dof()) {
    throw InputError("push u_H", "has " + std::to_string(u.size()) + " entries for a " +
                                     std::to_string(trajectory.dof()) + "-joint trajectory");
  }
  const std::optional<int> start = windowStart(trajectory, t);
  if (!start) return std::nullopt;
  Trajectory deformed = trajectory;
  apply(deformed.waypoints, *start, u);
  return deformed;
}

}  // namespace phri
