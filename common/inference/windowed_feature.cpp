#include <phri/inference/windowed_feature.hpp>

#include <algorithm>

namespace phri {

WindowedFeature::WindowedFeature(const Feature& feature, TrajectoryKinematics& kinematics,
                                 const Eigen::MatrixXd& plan, int start,
                                 const TrajectoryDeformation& deformation)
    : feature_(feature),
      kinematics_(kinematics),
      plan_(plan),
      deformation_(deformation),
      start_(start),
      // Waypoint r enters segments r−1 and r; the window moves waypoints start..start+n−1.
      first_segment_(std::max(0, start - 1)),
      last_segment_(std::min(static_cast<int>(plan.rows()) - 1, start + deformation.window())),
      deformed_(plan) {}

double WindowedFeature::value(const Eigen::VectorXd& u) { return evaluate(u, nullptr); }

double WindowedFeature::value(const Eigen::VectorXd& u, Eigen::VectorXd& gradient) {
  return evaluate(u, &gradient);
}

double WindowedFeature::evaluate(const Eigen::VectorXd& u, Eigen::VectorXd* gradient) {
  const int n = deformation_.window();
  deformed_.middleRows(start_, n) = plan_.middleRows(start_, n);
  deformation_.apply(deformed_, start_, u);
  kinematics_.reset(deformed_, gradient != nullptr);
  if (!gradient) return feature_.evaluateSegments(kinematics_, first_segment_, last_segment_, nullptr);
  waypoint_gradient_.setZero(plan_.rows(), plan_.cols());
  const double value = feature_.evaluateSegments(kinematics_, first_segment_, last_segment_, &waypoint_gradient_);
  // ∂w[start+k, j]/∂u_j = μ·H[k]
  *gradient = deformation_.mu() * (waypoint_gradient_.middleRows(start_, n).transpose() * deformation_.shape());
  return value;
}

}  // namespace phri
