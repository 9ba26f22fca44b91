#include <phri/features/feature.hpp>

#include <stdexcept>

namespace phri {

ConfigurationFeature::ConfigurationFeature(std::string name, int subdivisions)
    : Feature(std::move(name)), subdivisions_(subdivisions) {
  if (subdivisions < 1) throw std::invalid_argument("feature subdivisions must be >= 1");
}

double ConfigurationFeature::evaluateSegments(TrajectoryKinematics& kinematics, int first,
                                              int last, Eigen::MatrixXd* gradient) const {
  const int s_count = subdivisions_;
  Eigen::RowVectorXd dphi;
  double total = 0.0;
  for (int t = first; t < last; ++t) {
    for (int k = 1; k <= s_count; ++k) {
      const FrameSample& sample = kinematics.atSubsample(t, k, s_count);
      total += value(sample, gradient ? &dphi : nullptr);
      if (gradient) {
        // q = (1 − s) w_t + s w_{t+1}
        const double s = static_cast<double>(k) / s_count;
        if (k < s_count) gradient->row(t) += (1.0 - s) * dphi;
        gradient->row(t + 1) += s * dphi;
      }
    }
  }
  return total;
}

}  // namespace phri
