#include <phri/features/feature_set.hpp>

#include <phri/util/error.hpp>

namespace phri {

FeatureSet::FeatureSet(const RobotModel& model, FeatureFrame frame,
                       std::vector<std::shared_ptr<const Feature>> features)
    : features_(std::move(features)), kinematics_(model, frame) {}

std::vector<std::string> FeatureSet::names() const {
  std::vector<std::string> result;
  for (const auto& f : features_) result.push_back(f->name());
  return result;
}

std::vector<std::string> FeatureSet::learnableNames() const {
  std::vector<std::string> result;
  for (const auto& f : features_) {
    if (f->learnable()) result.push_back(f->name());
  }
  return result;
}

int FeatureSet::find(const std::string& name) const {
  for (int i = 0; i < size(); ++i) {
    if (features_[i]->name() == name) return i;
  }
  return -1;
}

FeatureSet FeatureSet::subset(const std::vector<std::string>& names) const {
  std::vector<std::shared_ptr<const Feature>> chosen;
  for (const auto& name : names) {
    const int i = find(name);
    if (i < 0) {
      std::string known;
      for (const auto& n : this->names()) known += (known.empty() ? "" : ", ") + n;
      throw InputError("feature '" + name + "'", "not among the task's features (" + known + ")");
    }
    chosen.push_back(features_[i]);
  }
  return FeatureSet(model(), kinematics_.frame(), std::move(chosen));
}

Eigen::VectorXd FeatureSet::evaluate(const Eigen::MatrixXd& waypoints) {
  kinematics_.reset(waypoints, false);
  Eigen::VectorXd values(size());
  for (int i = 0; i < size(); ++i) values[i] = features_[i]->evaluate(kinematics_, nullptr);
  return values;
}

Eigen::VectorXd FeatureSet::evaluate(const Eigen::MatrixXd& waypoints,
                                     std::vector<Eigen::MatrixXd>& gradients) {
  kinematics_.reset(waypoints, true);
  gradients.resize(size());
  Eigen::VectorXd values(size());
  for (int i = 0; i < size(); ++i) {
    gradients[i].setZero(waypoints.rows(), waypoints.cols());
    values[i] = features_[i]->evaluate(kinematics_, &gradients[i]);
  }
  return values;
}

}  // namespace phri
