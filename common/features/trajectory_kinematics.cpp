#include <phri/features/trajectory_kinematics.hpp>

namespace phri {

TrajectoryKinematics::TrajectoryKinematics(const RobotModel& model, FeatureFrame frame)
    : fk_(model), frame_(frame) {}

void TrajectoryKinematics::reset(const Eigen::MatrixXd& waypoints, bool with_jacobians) {
  waypoints_ = &waypoints;
  with_jacobians_ = with_jacobians;
  const int n = static_cast<int>(waypoints.rows());
  waypoint_samples_.resize(n);
  waypoint_ready_.assign(n, 0);
  for (auto& entry : subsamples_) entry.second.ready.clear();
}

void TrajectoryKinematics::compute(const Eigen::VectorXd& q, bool with_jacobian, FrameSample& out) {
  fk_.update(q);
  const Eigen::Isometry3d pose = fk_.linkPose(frame_.link) * frame_.offset;
  out.position = pose.translation();
  out.rotation = pose.linear();
  if (with_jacobian) fk_.worldPointJacobian(frame_.link, out.position, out.jacobian);
}

const FrameSample& TrajectoryKinematics::atWaypoint(int index) {
  if (!waypoint_ready_[index]) {
    q_scratch_ = waypoints_->row(index).transpose();
    compute(q_scratch_, with_jacobians_, waypoint_samples_[index]);
    waypoint_ready_[index] = 1;
  }
  return waypoint_samples_[index];
}

const FrameSample& TrajectoryKinematics::atSubsample(int segment, int k, int subdivisions) {
  if (k == subdivisions) return atWaypoint(segment + 1);
  if (k == 0) return atWaypoint(segment);
  Subsamples& cache = subsamples_[subdivisions];
  const int per_segment = subdivisions - 1;
  const size_t count = static_cast<size_t>(numWaypoints() - 1) * per_segment;
  if (cache.ready.size() != count) {
    cache.ready.assign(count, 0);
    cache.samples.resize(count);
  }
  const size_t slot = static_cast<size_t>(segment) * per_segment + (k - 1);
  if (!cache.ready[slot]) {
    const double s = static_cast<double>(k) / subdivisions;
    q_scratch_ = ((1.0 - s) * waypoints_->row(segment) + s * waypoints_->row(segment + 1)).transpose();
    compute(q_scratch_, with_jacobians_, cache.samples[slot]);
    cache.ready[slot] = 1;
  }
  return cache.samples[slot];
}

FrameSample TrajectoryKinematics::at(const Eigen::VectorXd& q, bool with_jacobian) {
  FrameSample sample;
  compute(q, with_jacobian, sample);
  return sample;
}

}  // namespace phri
