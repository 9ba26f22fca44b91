#pragma once
/// @file
/// Features φ of the robot's objective θᵀΦ(ξ) (Bobu et al. 2018, Method): each a class with
/// its value and analytic gradient. Add one by writing a class here-like and registering it in
/// feature_registry.cpp.

#include <Eigen/Core>
#include <string>

#include <phri/features/trajectory_kinematics.hpp>

namespace phri {

/// A feature of a trajectory: Φ(ξ), and dΦ/dξ with respect to every waypoint.
class Feature {
 public:
  explicit Feature(std::string name) : name_(std::move(name)) {}
  virtual ~Feature() = default;

  /// The name configs, messages and files use ("table", "cup", ...).
  const std::string& name() const { return name_; }
  /// True for features measured through the feature frame (all but efficiency).
  virtual bool needsKinematics() const { return true; }
  /// False for features whose weight is never learned from corrections (efficiency: it is
  /// the planner's smoothness term, not part of the person's hypothesis space).
  virtual bool learnable() const { return true; }

  /// Φ(ξ) of the trajectory `kinematics` was reset to. When `gradient` is non-null it must be
  /// waypoints × dof and dΦ/dξ is *added* to it; `kinematics` must then carry Jacobians.
  double evaluate(TrajectoryKinematics& kinematics, Eigen::MatrixXd* gradient) const {
    return evaluateSegments(kinematics, 0, kinematics.numWaypoints() - 1, gradient);
  }

  /// The part of Φ(ξ) from segments [first, last): segment t is the stretch from waypoint t to
  /// t+1, so waypoint r enters segments r−1 and r. Lets a caller that moves a few waypoints
  /// re-evaluate only what they touch.
  virtual double evaluateSegments(TrajectoryKinematics& kinematics, int first, int last,
                                  Eigen::MatrixXd* gradient) const = 0;

 private:
  std::string name_;
};

/// A feature that is a function φ(q) of one configuration, through the feature frame, summed
/// along the trajectory. With `subdivisions` S, Φ = Σ over segments t = 0..N−2 and
/// k = 1..S of φ(w_t + (k/S)(w_{t+1} − w_t)); S = 1 sums waypoints 1..N−1 (docs/reference.md).
class ConfigurationFeature : public Feature {
 public:
  ConfigurationFeature(std::string name, int subdivisions);

  int subdivisions() const { return subdivisions_; }

  /// φ at one frame sample; when `gradient` is non-null it is set to dφ/dq (size dof) from
  /// `sample.jacobian`.
  virtual double value(const FrameSample& sample, Eigen::RowVectorXd* gradient) const = 0;

  double evaluateSegments(TrajectoryKinematics& kinematics, int first, int last,
                          Eigen::MatrixXd* gradient) const override;

 private:
  int subdivisions_;
};

}  // namespace phri
