#include <phri/trajectory/trajectory.hpp>

#include <algorithm>
#include <cmath>

#include <phri/util/error.hpp>

namespace phri {

void Trajectory::validate(const std::string& source) const {
  if (waypoints.rows() < 2) throw InputError(source, "a trajectory needs at least two waypoints");
  if (times.size() != waypoints.rows()) {
    throw InputError(source, std::to_string(times.size()) + " times for " +
                                 std::to_string(waypoints.rows()) + " waypoints");
  }
  if (!joint_names.empty() && static_cast<int>(joint_names.size()) != dof()) {
    throw InputError(source, std::to_string(joint_names.size()) + " joint names for waypoints of " +
                                 std::to_string(dof()) + " joints");
  }
  if (!times.allFinite()) throw InputError(source, "non-finite time");
  if (!waypoints.allFinite()) throw InputError(source, "non-finite waypoint value");
  for (int i = 1; i < times.size(); ++i) {
    if (!(times[i] > times[i - 1])) {
      throw InputError(source, "times must strictly increase (times[" + std::to_string(i) + "] = " +
                                   std::to_string(times[i]) + ")");
    }
  }
}

int Trajectory::firstWaypointAfter(double t) const {
  return static_cast<int>(std::upper_bound(times.data(), times.data() + times.size(), t) - times.data());
}

Eigen::VectorXd Trajectory::positionAt(double t) const {
  const int n = numWaypoints();
  if (t <= times[0]) return waypoints.row(0).transpose();
  if (t >= times[n - 1]) return waypoints.row(n - 1).transpose();
  const int hi = firstWaypointAfter(t);
  const int lo = hi - 1;
  const double s = (t - times[lo]) / (times[hi] - times[lo]);
  return ((1.0 - s) * waypoints.row(lo) + s * waypoints.row(hi)).transpose();
}

Eigen::VectorXd Trajectory::velocityAt(double t) const {
  const int n = numWaypoints();
  if (t < times[0] || t >= times[n - 1]) return Eigen::VectorXd::Zero(dof());
  const int hi = firstWaypointAfter(t);
  const int lo = hi - 1;
  return ((waypoints.row(hi) - waypoints.row(lo)) / (times[hi] - times[lo])).transpose();
}

Trajectory Trajectory::straightLine(const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                                    double duration, double spacing,
                                    std::vector<std::string> joint_names) {
  if (start.size() != goal.size()) throw InputError("straight-line trajectory", "start and goal sizes differ");
  if (!(duration > 0.0) || !(spacing > 0.0)) {
    throw InputError("straight-line trajectory", "duration and waypoint spacing must be positive");
  }
  const int segments = std::max(1, static_cast<int>(std::lround(duration / spacing)));
  Trajectory trajectory;
  trajectory.joint_names = std::move(joint_names);
  trajectory.times = Eigen::VectorXd::LinSpaced(segments + 1, 0.0, duration);
  trajectory.waypoints.resize(segments + 1, start.size());
  for (int i = 0; i <= segments; ++i) {
    const double s = static_cast<double>(i) / segments;
    trajectory.waypoints.row(i) = ((1.0 - s) * start + s * goal).transpose();
  }
  return trajectory;
}

Eigen::VectorXd Trajectory::goal() const {
  return numWaypoints() > 0 ? Eigen::VectorXd(waypoints.row(numWaypoints() - 1).transpose()) : Eigen::VectorXd();
}

bool sameGoal(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && (a.size() == 0 || (a - b).cwiseAbs().maxCoeff() <= kSameGoalTolerance);
}

}  // namespace phri
