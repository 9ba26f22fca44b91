#include <phri/planning/trajectory_problem.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace phri {

TrajectoryProblem::TrajectoryProblem(const RobotModel& robot, FeatureSet features, Eigen::VectorXd weights,
                                     double efficiency_weight, CollisionChecker& checker, FeatureFrame frame,
                                     const PlannerOptions& options, Eigen::VectorXd start, PlanningGoal goal,
                                     int num_waypoints, double spacing)
    : robot_(robot),
      features_(std::move(features)),
      weights_(std::move(weights)),
      efficiency_weight_(efficiency_weight),
      checker_(checker),
      goal_kinematics_(robot, frame),
      options_(options),
      start_(std::move(start)),
      goal_(std::move(goal)),
      num_waypoints_(num_waypoints),
      dof_(robot.dof()),
      spacing_(spacing),
      max_step_(maxStep(robot, spacing)) {}

Eigen::VectorXd TrajectoryProblem::maxStep(const RobotModel& robot, double spacing) {
  Eigen::VectorXd step(robot.dof());
  for (int j = 0; j < step.size(); ++j) {
    const double v = robot.movableJoint(j).limits.velocity;
    step[j] = v > 0.0 ? v * spacing : 2e19;
  }
  return step;
}

Eigen::MatrixXd TrajectoryProblem::waypoints(const Eigen::VectorXd& x) const {
  Eigen::MatrixXd w(num_waypoints_, dof_);
  w.row(0) = start_.transpose();
  for (int t = 1; t < num_waypoints_; ++t) w.row(t) = x.segment(index(t, 0), dof_).transpose();
  return w;
}

Eigen::VectorXd TrajectoryProblem::variables(const Eigen::MatrixXd& w) const {
  Eigen::VectorXd x(numVariables());
  for (int t = 1; t < num_waypoints_; ++t) x.segment(index(t, 0), dof_) = w.row(t).transpose();
  return x;
}

void TrajectoryProblem::bounds(Eigen::VectorXd& lower, Eigen::VectorXd& upper) const {
  lower.resize(numVariables());
  upper.resize(numVariables());
  for (int t = 1; t < num_waypoints_; ++t) {
    for (int j = 0; j < dof_; ++j) {
      const JointLimits& limits = robot_.movableJoint(j).limits;
      lower[index(t, j)] = limits.has_position_limits ? limits.lower : -2e19;
      upper[index(t, j)] = limits.has_position_limits ? limits.upper : 2e19;
    }
  }
  if (goal_.joints) {
    lower.tail(dof_) = *goal_.joints;
    upper.tail(dof_) = *goal_.joints;
  }
  for (size_t k = 0; k < leading_steps_.size(); ++k) {
    lower.segment(index(static_cast<int>(k) + 1, 0), dof_) = leading_steps_[k];
    upper.segment(index(static_cast<int>(k) + 1, 0), dof_) = leading_steps_[k];
  }
}

double TrajectoryProblem::cost(const Eigen::MatrixXd& w, Eigen::VectorXd* gradient) {
  double value = 0.0;
  Eigen::MatrixXd dw;  // ∂cost/∂w, waypoints × dof
  if (gradient) dw.setZero(num_waypoints_, dof_);
  if (features_.size() > 0) {
    if (gradient) {
      const Eigen::VectorXd phi = features_.evaluate(w, gradients_);
      value += weights_.dot(phi);
      for (int i = 0; i < features_.size(); ++i) dw += weights_[i] * gradients_[i];
    } else {
      value += weights_.dot(features_.evaluate(w));
    }
  }
  for (int t = 0; t + 1 < num_waypoints_; ++t) {
    const Eigen::RowVectorXd step = w.row(t + 1) - w.row(t);
    value += efficiency_weight_ * step.squaredNorm();
    if (gradient) {
      dw.row(t + 1) += 2.0 * efficiency_weight_ * step;
      dw.row(t) -= 2.0 * efficiency_weight_ * step;
    }
  }
  if (gradient) *gradient = variables(dw);
  return value;
}

void TrajectoryProblem::efficiencyHessian(std::vector<int>& rows, std::vector<int>& columns,
                                          std::vector<double>& values) const {
  rows.clear(), columns.clear(), values.clear();
  const double w = 2.0 * efficiency_weight_;
  for (int t = 1; t < num_waypoints_; ++t) {
    const double diagonal = t + 1 < num_waypoints_ ? 2.0 * w : w;
    for (int j = 0; j < dof_; ++j) {
      rows.push_back(index(t, j)), columns.push_back(index(t, j)), values.push_back(diagonal);
      if (t + 1 < num_waypoints_) {
        rows.push_back(index(t + 1, j)), columns.push_back(index(t, j)), values.push_back(-w);
      }
    }
  }
}

Eigen::VectorXd TrajectoryProblem::featureValues(const Eigen::MatrixXd& w) {
  Eigen::VectorXd values(features_.size() + 1);
  if (features_.size() > 0) values.head(features_.size()) = features_.evaluate(w);
  double efficiency = 0.0;
  for (int t = 0; t + 1 < num_waypoints_; ++t) efficiency += (w.row(t + 1) - w.row(t)).squaredNorm();
  values[features_.size()] = efficiency;
  return values;
}

void TrajectoryProblem::goalResidual(const Eigen::MatrixXd& w, Eigen::VectorXd& residual, Eigen::MatrixXd* jacobian) {
  if (!goal_.position) {
    residual.resize(0);
    if (jacobian) jacobian->resize(0, dof_);
    return;
  }
  const FrameSample sample = goal_kinematics_.at(w.row(num_waypoints_ - 1).transpose(), jacobian != nullptr);
  const int rows = goal_.orientation ? 12 : 3;
  residual.resize(rows);
  residual.head<3>() = sample.position - *goal_.position;
  if (jacobian) {
    jacobian->resize(rows, dof_);
    jacobian->topRows<3>() = sample.jacobian.topRows<3>();
  }
  if (!goal_.orientation) return;
  const Eigen::Matrix3d& R = sample.rotation;
  for (int k = 0; k < 3; ++k) {
    residual.segment<3>(3 + 3 * k) = R.col(k) - goal_.orientation->col(k);
    // dr_k = ω × r_k = −[r_k]× ω.
    if (jacobian) {
      Eigen::Matrix3d cross;
      cross << 0, -R(2, k), R(1, k), R(2, k), 0, -R(0, k), -R(1, k), R(0, k), 0;
      jacobian->middleRows<3>(3 + 3 * k) = -cross * sample.jacobian.bottomRows<3>();
    }
  }
}

void TrajectoryProblem::freezeSubsteps(const Eigen::MatrixXd& w, double factor, int minimum) {
  frozen_substeps_ = checker_.substepCounts(w, options_.substep_length);
  for (int& count : frozen_substeps_) count = std::max(minimum, static_cast<int>(std::ceil(factor * count)));
}

std::vector<int> TrajectoryProblem::segmentsOffTheGrid(const Eigen::MatrixXd& w) const {
  std::vector<int> segments;
  if (frozen_substeps_.empty()) return segments;
  const std::vector<int> own = checker_.substepCounts(w, options_.substep_length);
  for (size_t t = 0; t < own.size(); ++t) {
    if (own[t] != frozen_substeps_[t]) segments.push_back(static_cast<int>(t));
  }
  return segments;
}

bool TrajectoryProblem::measurePair(int segment, int pair) {
  if (measured_pairs_.empty()) measured_pairs_.resize(num_waypoints_ - 1);
  std::vector<int>& pairs = measured_pairs_.at(segment);
  const auto at = std::lower_bound(pairs.begin(), pairs.end(), pair);
  if (at != pairs.end() && *at == pair) return false;
  pairs.insert(at, pair);
  return true;
}

double TrajectoryProblem::margin(int pair) const {
  return checker_.pairs()[pair].self() ? options_.self_margin : options_.margin;
}

void TrajectoryProblem::collisionTerms(const Eigen::MatrixXd& w, std::vector<CollisionTerm>& terms,
                                       bool with_gradients) {
  terms.clear();
  const std::vector<int> own =
      frozen_substeps_.empty() ? checker_.substepCounts(w, options_.substep_length) : std::vector<int>{};
  const std::vector<int>& counts = frozen_substeps_.empty() ? own : frozen_substeps_;
  for (int t = static_cast<int>(leading_steps_.size()); t + 1 < num_waypoints_; ++t) {
    appendSegmentTerms(t, w, counts[t], terms, with_gradients);
  }
}

void TrajectoryProblem::refreshCollisionTerms(const Eigen::MatrixXd& w, std::vector<CollisionTerm>& terms,
                                              const std::vector<int>& segments, bool with_gradients) {
  if (segments.empty()) return;
  std::vector<CollisionTerm> old;
  old.swap(terms);
  terms.reserve(old.size());
  auto next = old.begin();
  for (const int t : segments) {
    if (t < static_cast<int>(leading_steps_.size()) || t + 1 >= num_waypoints_) continue;
    for (; next != old.end() && next->segment < t; ++next) terms.push_back(std::move(*next));
    while (next != old.end() && next->segment == t) ++next;
    const int substeps = frozen_substeps_.empty()
                             ? checker_.substeps(w.row(t).transpose(), w.row(t + 1).transpose(), options_.substep_length)
                             : frozen_substeps_[t];
    appendSegmentTerms(t, w, substeps, terms, with_gradients);
  }
  for (; next != old.end(); ++next) terms.push_back(std::move(*next));
}

void TrajectoryProblem::appendSegmentTerms(int t, const Eigen::MatrixXd& w, int substeps,
                                           std::vector<CollisionTerm>& terms, bool with_gradients) {
  static const std::vector<int> no_pairs;
  std::map<int, double> worst;  // pair → its largest value within the segment
  const size_t first = terms.size();
  const Eigen::VectorXd q0 = w.row(t).transpose(), q1 = w.row(t + 1).transpose();
  Eigen::VectorXd q(dof_);
  for (int k = 1; k <= substeps; ++k) {
    const double s = static_cast<double>(k) / substeps;
    q = (1.0 - s) * q0 + s * q1;
    checker_.contacts(q, contacts_, with_gradients, measured_pairs_.empty() ? no_pairs : measured_pairs_[t]);
    for (Contact& contact : contacts_) {
      const double value = margin(contact.pair) + options_.margin_buffer - contact.distance;
      const auto [it, fresh] = worst.emplace(contact.pair, value);
      if (!fresh) it->second = std::max(it->second, value);
      CollisionTerm term{t, s, contact.pair, value, {}};
      if (with_gradients) term.gradient = -contact.gradient;
      terms.push_back(std::move(term));
    }
  }
  // Keep the sub-steps within the window of their pair's worst in this segment (at a tie in
  // a zero window, the first).
  size_t kept = first;
  for (size_t i = first; i < terms.size(); ++i) {
    double& pair_worst = worst[terms[i].pair];
    if (terms[i].value < pair_worst - options_.substep_row_window) continue;
    if (options_.substep_row_window <= 0.0) pair_worst = std::numeric_limits<double>::infinity();
    if (kept != i) terms[kept] = std::move(terms[i]);
    ++kept;
  }
  terms.resize(kept);
}

}  // namespace phri
