#pragma once
/// @file
/// The features of Bobu et al. (CoRL 2018) and the authors' code (docs/reference.md).
/// Positions are in the world frame, m; "EE" is the feature frame.

#include <Eigen/Core>

#include <phri/features/feature.hpp>

namespace phri {

/// Path length in joint space: Φ = Σ_t ‖w_{t+1} − w_t‖². The planner's smoothness term; never learned.
class EfficiencyFeature : public Feature {
 public:
  EfficiencyFeature() : Feature("efficiency") {}
  bool needsKinematics() const override { return false; }
  bool learnable() const override { return false; }
  double evaluateSegments(TrajectoryKinematics& kinematics, int first, int last,
                          Eigen::MatrixXd* gradient) const override;
};

/// Height of the EE: φ = z_EE. Lower is closer to the table.
class TableHeightFeature : public ConfigurationFeature {
 public:
  TableHeightFeature() : ConfigurationFeature("table", 1) {}
  double value(const FrameSample& sample, Eigen::RowVectorXd* gradient) const override;
};

/// Tilt of the carried cup: φ = pitch(EE) + offset, pitch = atan2(−R₂₀, √(R₂₁² + R₂₂²)).
/// With the JACO's link 7 and offset 1.5, φ is near zero when the cup is upright.
class CupOrientationFeature : public ConfigurationFeature {
 public:
  explicit CupOrientationFeature(double offset) : ConfigurationFeature("cup", 1), offset_(offset) {}
  double value(const FrameSample& sample, Eigen::RowVectorXd* gradient) const override;

 private:
  double offset_;
};

/// Intrusion into a disc around an object in the horizontal plane, sub-sampled between
/// waypoints: φ = max(0, r − ‖xy_EE − xy_object‖). Used for the human (r 0.7) and laptop (r 0.4).
class ProximityFeature : public ConfigurationFeature {
 public:
  ProximityFeature(std::string name, const Eigen::Vector3d& object_position, double radius,
                   int subdivisions);
  double value(const FrameSample& sample, Eigen::RowVectorXd* gradient) const override;

 private:
  Eigen::Vector2d centre_;
  double radius_;
};

/// Distance of the EE from the robot's base origin: φ = ‖p_EE‖.
class OriginDistanceFeature : public ConfigurationFeature {
 public:
  OriginDistanceFeature() : ConfigurationFeature("origin", 1) {}
  double value(const FrameSample& sample, Eigen::RowVectorXd* gradient) const override;
};

}  // namespace phri
