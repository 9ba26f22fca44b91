#include <phri/features/builtin_features.hpp>

#include <cmath>

#include <phri/util/error.hpp>

namespace phri {

double EfficiencyFeature::evaluateSegments(TrajectoryKinematics& kinematics, int first, int last,
                                           Eigen::MatrixXd* gradient) const {
  const Eigen::MatrixXd& w = kinematics.waypoints();
  double total = 0.0;
  for (int t = first; t < last; ++t) {
    const Eigen::RowVectorXd step = w.row(t + 1) - w.row(t);
    total += step.squaredNorm();
    if (gradient) {
      gradient->row(t + 1) += 2.0 * step;
      gradient->row(t) -= 2.0 * step;
    }
  }
  return total;
}

double TableHeightFeature::value(const FrameSample& sample, Eigen::RowVectorXd* gradient) const {
  if (gradient) *gradient = sample.jacobian.row(2);
  return sample.position.z();
}

CupOrientationFeature::Form CupOrientationFeature::parseForm(const std::string& text, const std::string& where) {
  if (text == "pitch") return Form::kPitch;
  if (text == "upright") return Form::kUpright;
  throw InputError(where, "cup form '" + text + "' is neither 'pitch' nor 'upright'");
}

double CupOrientationFeature::value(const FrameSample& sample, Eigen::RowVectorXd* gradient) const {
  const Eigen::Matrix3d& r = sample.rotation;
  const int dof = static_cast<int>(sample.jacobian.cols());
  // dR/dq_j = [ω_j]× R, so the bottom row changes by (ω_j × R.col(c))_z.
  if (form_ == Form::kUpright) {
    if (gradient) {
      gradient->resize(dof);
      for (int j = 0; j < dof; ++j) (*gradient)(j) = -sample.jacobian.col(j).tail<3>().cross(r.col(0)).z();
    }
    return 1.0 - r(2, 0);
  }
  const double a = -r(2, 0);
  const double b = std::hypot(r(2, 1), r(2, 2));
  const double pitch = std::atan2(a, b);
  if (gradient) {
    gradient->resize(dof);
    const double safe_b = std::max(b, 1e-12);  // pitch = ±90° is a gimbal singularity (a² + b² = 1)
    for (int j = 0; j < dof; ++j) {
      const Eigen::Vector3d omega = sample.jacobian.col(j).tail<3>();
      const double dr20 = omega.cross(r.col(0)).z();
      const double dr21 = omega.cross(r.col(1)).z();
      const double dr22 = omega.cross(r.col(2)).z();
      const double da = -dr20;
      const double db = (r(2, 1) * dr21 + r(2, 2) * dr22) / safe_b;
      (*gradient)(j) = b * da - a * db;
    }
  }
  return pitch + offset_;
}

ProximityFeature::ProximityFeature(std::string name, const Eigen::Vector3d& object_position,
                                   double radius, int subdivisions)
    : ConfigurationFeature(std::move(name), subdivisions),
      centre_(object_position.head<2>()),
      radius_(radius) {}

double ProximityFeature::value(const FrameSample& sample, Eigen::RowVectorXd* gradient) const {
  const Eigen::Vector2d offset = sample.position.head<2>() - centre_;
  const double distance = offset.norm();
  const double intrusion = radius_ - distance;
  if (gradient) {
    gradient->setZero(sample.jacobian.cols());
    if (intrusion > 0.0 && distance > 1e-12) {
      *gradient = -(offset / distance).transpose() * sample.jacobian.topRows<2>();
    }
  }
  return intrusion > 0.0 ? intrusion : 0.0;
}

double OriginDistanceFeature::value(const FrameSample& sample, Eigen::RowVectorXd* gradient) const {
  const double distance = sample.position.norm();
  if (gradient) {
    gradient->setZero(sample.jacobian.cols());
    if (distance > 1e-12) *gradient = (sample.position / distance).transpose() * sample.jacobian.topRows<3>();
  }
  return distance;
}

}  // namespace phri
