#include <phri/experiment/metrics.hpp>

#include <phri/util/error.hpp>

namespace phri {

std::vector<Eigen::VectorXd> thetaVectors(const std::vector<ThetaState>& path) {
  std::vector<Eigen::VectorXd> out;
  for (const auto& state : path) out.push_back(state.theta);
  return out;
}

StudyRegret studyRegret(const Eigen::VectorXd& theta_star, const Eigen::VectorXd& phi_ideal, const Eigen::VectorXd& phi_actual,
              const std::vector<bool>& counted) {
  if (phi_ideal.size() != theta_star.size() || phi_actual.size() != theta_star.size() ||
      static_cast<Eigen::Index>(counted.size()) != theta_star.size()) {
    throw InputError("regret", "θ*, Φ(ξ_θ*), Φ(ξ_actual) and the counted mask must have one entry per task feature");
  }
  StudyRegret r;
  r.feature_gap = (phi_ideal - phi_actual).cwiseAbs();
  for (Eigen::Index i = 0; i < theta_star.size(); ++i) {
    if (counted[static_cast<size_t>(i)]) r.features += r.feature_gap[i];
  }
  r.cost = theta_star.dot(phi_actual) - theta_star.dot(phi_ideal);
  return r;
}

}  // namespace phri
