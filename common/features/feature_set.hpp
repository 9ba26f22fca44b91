#pragma once
/// @file
/// An ordered set of features sharing one feature frame, evaluated together so each
/// configuration's kinematics is computed once.

#include <memory>
#include <string>
#include <vector>

#include <phri/features/feature.hpp>

namespace phri {

class FeatureSet {
 public:
  FeatureSet(const RobotModel& model, FeatureFrame frame, std::vector<std::shared_ptr<const Feature>> features);

  int size() const { return static_cast<int>(features_.size()); }
  const Feature& feature(int i) const { return *features_.at(i); }
  std::vector<std::string> names() const;
  /// Names of the features whose weights are learned (all but efficiency), in order.
  std::vector<std::string> learnableNames() const;
  /// Index of the feature called `name`, or -1.
  int find(const std::string& name) const;
  /// The features named, in the order given; throws InputError for an unknown name.
  FeatureSet subset(const std::vector<std::string>& names) const;

  /// Φ(ξ) per feature for waypoints (rows) × joints (columns).
  Eigen::VectorXd evaluate(const Eigen::MatrixXd& waypoints);
  /// Φ(ξ) per feature and dΦ_i/dξ (waypoints × joints) into `gradients` (resized).
  Eigen::VectorXd evaluate(const Eigen::MatrixXd& waypoints, std::vector<Eigen::MatrixXd>& gradients);

  TrajectoryKinematics& kinematics() { return kinematics_; }
  const RobotModel& model() const { return kinematics_.model(); }

 private:
  std::vector<std::shared_ptr<const Feature>> features_;
  TrajectoryKinematics kinematics_;
};

}  // namespace phri
