#include <phri/sim/person_model.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include <phri/util/error.hpp>
#include <phri/util/log_odds.hpp>

namespace phri {
namespace {

double normal(std::mt19937_64& rng) { return std::normal_distribution<double>(0.0, 1.0)(rng); }

void checkResidual(const ResidualDirection& r, int dof, const std::string& where) {
  if (r.mean.size() != dof || r.covariance.rows() != dof || r.covariance.cols() != dof) {
    throw InputError(where, "mean must have " + std::to_string(dof) + " entries and covariance be " +
                                std::to_string(dof) + "x" + std::to_string(dof));
  }
  if (!r.mean.allFinite() || !r.covariance.allFinite()) throw InputError(where, "is not finite");
  if ((r.covariance - r.covariance.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + r.covariance.cwiseAbs().maxCoeff())) {
    throw InputError(where, "covariance is not symmetric");
  }
  const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(r.covariance).eigenvalues().minCoeff();
  if (smallest < -1e-9) throw InputError(where, "covariance is not positive semi-definite");
}

}  // namespace

double RandomEffect::meanFor(const std::string& feature) const {
  const auto it = mean.find(feature);
  return it != mean.end() ? it->second : mean.at("default");
}

double RandomEffect::withinSdFor(const std::string& feature) const {
  const auto it = within_person_sd_by_feature.find(feature);
  return it != within_person_sd_by_feature.end() ? it->second : within_person_sd;
}

double LogNormal::median() const { return shift + std::exp(log_mean); }

double LogNormal::draw(std::mt19937_64& rng) const { return shift + std::exp(log_mean + log_sd * normal(rng)); }

const std::string& PersonPopulation::residualKey(const std::string& feature) const {
  static const std::string fallback = "default";
  return residual.count(feature) ? residual.find(feature)->first : fallback;
}

void PersonPopulation::validate(const std::string& where) const {
  if (dof < 1) throw InputError(where, "dof must be at least 1");
  for (const auto* effect : {&efficiency, &magnitude}) {
    const std::string name = effect == &efficiency ? "efficiency" : "magnitude";
    if (!effect->mean.count("default")) throw InputError(where + ": " + name, "needs a 'default' mean");
    for (const auto& [feature, value] : effect->mean) {
      if (!std::isfinite(value)) throw InputError(where + ": " + name + ".mean." + feature, "is not finite");
    }
    for (const auto& [feature, sd] : effect->within_person_sd_by_feature) {
      if (!(sd >= 0.0) || !std::isfinite(sd)) throw InputError(where + ": " + name + ".within_person_sd_by_feature." + feature, "must be finite and >= 0");
    }
    if (!(effect->between_person_sd >= 0.0) || !(effect->within_person_sd >= 0.0) ||
        !std::isfinite(effect->between_person_sd) || !std::isfinite(effect->within_person_sd)) {
      throw InputError(where + ": " + name, "standard deviations must be finite and >= 0");
    }
  }
  if (!residual.count("default")) throw InputError(where + ": residual", "needs a 'default' entry");
  for (const auto& [feature, r] : residual) checkResidual(r, dof, where + ": residual." + feature);
  checkResidual(accident, dof, where + ": accident");
  if (accident.mean.norm() + accident.covariance.trace() <= 0.0) throw InputError(where + ": accident", "is all zero");
  for (const auto& [name, d] : {std::pair<const char*, const LogNormal*>{"first_push", &first_push}, {"gap", &gap}}) {
    if (!std::isfinite(d->log_mean) || !(d->log_sd >= 0.0) || !std::isfinite(d->log_sd) || !(d->shift >= 0.0) ||
        !std::isfinite(d->shift)) {
      throw InputError(where + ": " + name, "log_mean must be finite, log_sd and shift finite and >= 0");
    }
  }
  if (detection_thresholds.size() != 0 &&
      (detection_thresholds.size() != dof || !detection_thresholds.allFinite() || detection_thresholds.minCoeff() <= 0.0)) {
    throw InputError(where + ": detection_thresholds", "must be empty or " + std::to_string(dof) + " positive numbers");
  }
  if (!(stop_probability > 0.0 && stop_probability <= 1.0)) throw InputError(where + ": stop_probability", "must be in (0, 1]");
  if (!(push_duration > 0.0) || !(release_margin >= 0.0) || !std::isfinite(push_duration) || !std::isfinite(release_margin)) {
    throw InputError(where, "push_duration must be > 0 and release_margin >= 0");
  }
}

Eigen::MatrixXd covarianceRoot(const Eigen::MatrixXd& covariance) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(covariance);
  const Eigen::VectorXd roots = eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return eigen.eigenvectors() * roots.asDiagonal() * eigen.eigenvectors().transpose();
}

PersonModel::PersonModel(PersonPopulation population, PersonTraits traits)
    : population_(std::move(population)), traits_(traits) {
  population_.validate("person population");
  for (const auto& [feature, r] : population_.residual) residual_roots_[feature] = covarianceRoot(r.covariance);
  accident_root_ = covarianceRoot(population_.accident.covariance);
}

PersonTraits PersonModel::drawTraits(const PersonPopulation& population, std::mt19937_64& rng) {
  PersonTraits t;
  t.efficiency_offset = population.efficiency.between_person_sd * normal(rng);
  t.magnitude_offset = population.magnitude.between_person_sd * normal(rng);
  return t;
}

Eigen::VectorXd PersonModel::drawResidual(const ResidualDirection& residual, const Eigen::MatrixXd& root,
                                          std::mt19937_64& rng) const {
  Eigen::VectorXd z(population_.dof);
  for (int i = 0; i < z.size(); ++i) z[i] = normal(rng);
  return residual.mean + root * z;
}

Eigen::VectorXd PersonModel::correctionDirection(const std::string& feature, const Eigen::VectorXd& descent,
                                                 std::mt19937_64& rng) const {
  if (descent.size() != population_.dof || !(descent.norm() > 0.0) || !descent.allFinite()) {
    throw InputError("person model", "descent direction must be finite, non-zero, of size " + std::to_string(population_.dof));
  }
  const Eigen::VectorXd d = descent.normalized();
  const double rho = logistic(population_.efficiency.meanFor(feature) + traits_.efficiency_offset +
                              population_.efficiency.withinSdFor(feature) * normal(rng));
  const double kappa = std::sqrt(rho);
  const std::string& name = population_.residualKey(feature);
  // The ignored part: drawn until it has a component off d (a draw exactly along d has
  // probability zero for a non-degenerate covariance; the bound keeps the loop finite anyway).
  Eigen::VectorXd e = Eigen::VectorXd::Zero(d.size());
  for (int attempt = 0; attempt < 16 && !(e.norm() > 1e-9); ++attempt) {
    const Eigen::VectorXd z = drawResidual(population_.residual.at(name), residual_roots_.at(name), rng);
    e = z - z.dot(d) * d;
  }
  if (!(e.norm() > 1e-9)) return d;
  return (kappa * d + std::sqrt(1.0 - rho) * e.normalized()).normalized();
}

Eigen::VectorXd PersonModel::accidentDirection(std::mt19937_64& rng) const {
  Eigen::VectorXd z = Eigen::VectorXd::Zero(population_.dof);
  for (int attempt = 0; attempt < 16 && !(z.norm() > 1e-9); ++attempt) z = drawResidual(population_.accident, accident_root_, rng);
  if (!(z.norm() > 1e-9)) z = Eigen::VectorXd::Unit(population_.dof, 0);
  return z.normalized();
}

double detectableMagnitude(const Eigen::VectorXd& thresholds, const Eigen::VectorXd& direction) {
  if (thresholds.size() == 0) return 0.0;
  double smallest = std::numeric_limits<double>::infinity();
  for (int j = 0; j < thresholds.size() && j < direction.size(); ++j) {
    if (std::abs(direction[j]) > 0.0) smallest = std::min(smallest, thresholds[j] / std::abs(direction[j]));
  }
  return smallest;
}

double PersonModel::magnitude(const std::string& feature, const Eigen::VectorXd& direction, std::mt19937_64& rng) const {
  const double mean = population_.magnitude.meanFor(feature) + traits_.magnitude_offset;
  const double floor = detectableMagnitude(population_.detection_thresholds, direction);
  // Rejection from the person's distribution above the detectable size; a direction that
  // needs an implausibly hard push (beyond 1000 draws) is pushed just hard enough.
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const double m = std::exp(mean + population_.magnitude.withinSdFor(feature) * normal(rng));
    if (m > floor) return m;
  }
  return std::isfinite(floor) ? 1.01 * floor : std::exp(mean);
}

double PersonModel::firstPushTime(std::mt19937_64& rng) const { return population_.first_push.draw(rng); }

double PersonModel::gap(std::mt19937_64& rng) const { return population_.gap.draw(rng); }

bool PersonModel::stopsAfterPush(std::mt19937_64& rng) const {
  return std::uniform_real_distribution<double>(0.0, 1.0)(rng) < population_.stop_probability;
}

}  // namespace phri
