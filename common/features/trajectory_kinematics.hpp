#pragma once
/// @file
/// The frame that features are measured at, evaluated along a trajectory with each forward
/// kinematics call made at most once per configuration.

#include <Eigen/Core>
#include <map>
#include <vector>

#include <phri/robot/forward_kinematics.hpp>

namespace phri {

/// Where features look at the robot: a link and a fixed offset from its frame
/// (docs/reference.md: the link-7 origin of the JACO).
struct FeatureFrame {
  int link = -1;
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
};

/// Pose and Jacobian of the feature frame at one configuration.
struct FrameSample {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();   ///< world, m
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< world from frame
  Jacobian jacobian;  ///< 6×dof at `position`; filled only when Jacobians were asked for
};

/// Samples the feature frame at the waypoints of a trajectory and at evenly spaced points
/// between consecutive waypoints, caching every sample until the next reset().
class TrajectoryKinematics {
 public:
  TrajectoryKinematics(const RobotModel& model, FeatureFrame frame);

  const RobotModel& model() const { return fk_.model(); }
  const FeatureFrame& frame() const { return frame_; }

  /// Starts on a new trajectory (rows = waypoints, columns = joints). `waypoints` must outlive
  /// the samples taken from it. With `with_jacobians` false, samples carry no Jacobian.
  void reset(const Eigen::MatrixXd& waypoints, bool with_jacobians);
  bool withJacobians() const { return with_jacobians_; }
  const Eigen::MatrixXd& waypoints() const { return *waypoints_; }
  int numWaypoints() const { return static_cast<int>(waypoints_->rows()); }

  /// The frame at waypoint `index`.
  const FrameSample& atWaypoint(int index);
  /// The frame at q = w[segment] + (k / subdivisions)(w[segment+1] − w[segment]),
  /// 1 ≤ k ≤ subdivisions; k = subdivisions is waypoint segment+1.
  const FrameSample& atSubsample(int segment, int k, int subdivisions);
  /// The frame at an arbitrary configuration (not cached).
  FrameSample at(const Eigen::VectorXd& q, bool with_jacobian);

 private:
  void compute(const Eigen::VectorXd& q, bool with_jacobian, FrameSample& out);

  ForwardKinematics fk_;
  FeatureFrame frame_;
  const Eigen::MatrixXd* waypoints_ = nullptr;
  bool with_jacobians_ = false;
  std::vector<FrameSample> waypoint_samples_;
  std::vector<char> waypoint_ready_;
  struct Subsamples {
    std::vector<FrameSample> samples;  // (segment, k) for 1 ≤ k < subdivisions
    std::vector<char> ready;
  };
  std::map<int, Subsamples> subsamples_;  // by subdivision count
  Eigen::VectorXd q_scratch_;
};

}  // namespace phri
