#pragma once
/// @file
/// The features of Bobu et al. (CoRL 2018) and the authors' code (docs/reference.md).
/// Positions are in the world frame, m; "EE" is the feature frame.

#include <Eigen/Core>
#include <string>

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

/// Tilt of the carried cup, in one of two forms:
/// - `kPitch`, the authors' (it reproduces the ΔΦ of their recorded pushes): φ = pitch(EE) +
///   offset, pitch = atan2(−R₂₀, √(R₂₁² + R₂₂²)). With the JACO's link 7 and offset 1.5, φ is
///   near zero when the cup is upright. Its minimum, pitch = −π/2, is a kink: √(R₂₁² + R₂₂²)
///   is 0 there, and along any rotation through it φ rises again at slope 1. A correction that
///   carries the cup past upright therefore raises Φ to first order, and the learner reads it as
///   a wish to tilt the cup (docs/results.md, "The cup's fold").
/// - `kUpright`: φ = 1 − R₂₀ = 1 + sin(pitch), the smooth form of later work by the same group.
///   Its gradient is the pitch's times cos(pitch), so it points the same way, but its minimum
///   (R₂₀ = 1, the same posture) is quadratic: a correction past upright changes Φ to second
///   order only.
class CupOrientationFeature : public ConfigurationFeature {
 public:
  enum class Form { kPitch, kUpright };
  /// "pitch" or "upright"; throws InputError naming `where` otherwise.
  static Form parseForm(const std::string& text, const std::string& where);

  explicit CupOrientationFeature(double offset, Form form = Form::kPitch)
      : ConfigurationFeature("cup", 1), offset_(offset), form_(form) {}
  double value(const FrameSample& sample, Eigen::RowVectorXd* gradient) const override;

 private:
  double offset_;  // the pitch form's; 0 for the upright form
  Form form_;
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
