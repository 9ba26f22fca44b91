#include <phri/sim/simulated_human.hpp>

#include <fmt/format.h>

#include <cmath>

#include <phri/inference/windowed_feature.hpp>
#include <phri/util/error.hpp>

namespace phri {
namespace {

constexpr double kStep = 1e-5;  // central differences in position (m) and rotation (rad)

}  // namespace

PersonStyle parsePersonStyle(const std::string& text, const std::string& where) {
  if (text == "wrench") return PersonStyle::kWrench;
  if (text == "calibrated") return PersonStyle::kCalibrated;
  throw InputError(where, "person model '" + text + "' is neither 'wrench' nor 'calibrated'");
}

const char* toString(PersonStyle style) { return style == PersonStyle::kCalibrated ? "calibrated" : "wrench"; }

SimulatedHuman::SimulatedHuman(const FeatureSet& features, SimulatedHumanConfig config)
    : features_(features), config_(std::move(config)), rng_(config_.seed), fk_(features_.model()) {
  const char* where = "simulated human";
  if (calibrated()) {
    if (!config_.person) throw InputError(where, "a calibrated person needs a population (people file)");
    if (config_.person->population().dof != features_.model().dof()) {
      throw InputError(where, "the people file is for " + std::to_string(config_.person->population().dof) +
                                  " joints, the robot has " + std::to_string(features_.model().dof()));
    }
    if (!std::isfinite(config_.deformation_mu) || config_.deformation_mu == 0.0) throw InputError(where, "deformation_mu must be finite and non-zero");
    deformation_.emplace(config_.deformation_window, config_.deformation_mu);  // throws for a bad window
  }
  if (config_.theta_star.empty() && !(calibrated() && config_.accidental)) throw InputError(where, "theta_star names no feature");
  // The features are shared, immutable objects; the person only evaluates them.
  std::vector<std::string> names;
  for (const auto& [name, weight] : config_.theta_star) names.push_back(name);
  features_.subset(names);  // throws InputError naming an unknown feature
  for (size_t i = 0; i < names.size(); ++i) {
    // features_ owns the features for this object's lifetime.
    const auto* feature = dynamic_cast<const ConfigurationFeature*>(&features_.feature(features_.find(names[i])));
    if (!feature) throw InputError(where, "feature '" + names[i] + "' is not a function of one configuration; a push cannot target it");
    if (!std::isfinite(config_.theta_star[names[i]])) throw InputError(where, "theta_star." + names[i] + " is not finite");
    terms_.emplace_back(feature, config_.theta_star[names[i]]);
  }
  if (!(config_.skill >= 0.0 && config_.skill <= 1.0)) throw InputError(where, "skill must be in [0, 1]");
  if (!(config_.push_duration > 0.0) || !(config_.force >= 0.0) || !(config_.lever > 0.0) ||
      !(config_.lookahead >= 0.0) || !(config_.lookahead_step > 0.0) || !(config_.cooldown >= 0.0) ||
      !(config_.magnitude_noise >= 0.0) || !(config_.wrench_hold > 0.0)) {
    throw InputError(where, "push_duration, lever, lookahead_step and wrench_hold must be > 0; force, lookahead, "
                            "cooldown and magnitude_noise >= 0");
  }
  if (features_.model().findLink(config_.link) < 0) throw InputError(where, "no link '" + config_.link + "'");
  startTask();
}

void SimulatedHuman::startTask() {
  stopped_ = false;
  next_push_utime_ = 0;
  if (calibrated()) first_push_time_ = config_.person->firstPushTime(rng_);
}

void SimulatedHuman::setPlan(const TimedPlan& plan) {
  // A plan to another goal is another task: a calibrated person who stopped starts again.
  const bool new_task = plan_ && plan_->trajectory.numWaypoints() > 0 && plan.trajectory.numWaypoints() > 0 &&
                        plan_->trajectory.dof() == plan.trajectory.dof() &&
                        !sameGoal(plan_->trajectory.goal(), plan.trajectory.goal());
  plan_ = plan;
  if (new_task && calibrated()) startTask();
}

double SimulatedHuman::cost(const FrameSample& sample) const {
  if (terms_.empty()) return 1.0;  // an accidental bumper is never content
  double c = 0.0;
  for (const auto& [feature, weight] : terms_) c += weight * feature->value(sample, nullptr);
  return c;
}

double SimulatedHuman::cost(const Eigen::VectorXd& q) { return cost(features_.kinematics().at(q, false)); }

Eigen::Matrix<double, 6, 1> SimulatedHuman::costGradient(const Eigen::VectorXd& q) {
  const FrameSample base = features_.kinematics().at(q, false);
  Eigen::Matrix<double, 6, 1> g;
  for (int k = 0; k < 3; ++k) {
    FrameSample plus = base, minus = base;
    plus.position[k] += kStep;
    minus.position[k] -= kStep;
    g[k] = (cost(plus) - cost(minus)) / (2 * kStep);
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(kStep, Eigen::Vector3d::Unit(k)).toRotationMatrix();
    plus = base;
    minus = base;
    plus.rotation = turn * base.rotation;
    minus.rotation = turn.transpose() * base.rotation;
    g[3 + k] = (cost(plus) - cost(minus)) / (2 * kStep);
  }
  return g;
}

Eigen::Matrix<double, 6, 1> SimulatedHuman::bestDirection(const Eigen::VectorXd& q) {
  Eigen::Matrix<double, 6, 1> g = costGradient(q);
  g.tail<3>() /= config_.lever;  // a torque τ costs the hand a force τ / lever
  const double norm = g.norm();
  if (!(norm > 1e-9)) return Eigen::Matrix<double, 6, 1>::Zero();
  return -g / norm;
}

std::optional<TimedWrench> SimulatedHuman::observe(const ArmStatus& s) {
  const int n = features_.model().dof();
  // Broken, stale or far-future samples (a replayed or reordered status) are not seen at all.
  ignored_.reset();
  if (s.q.size() != n || !s.q.allFinite() || !std::isfinite(s.trajectory_time)) {
    ignored_ = "status " + std::to_string(s.seq) + ": wrong size or not finite";
    return std::nullopt;
  }
  if (auto reason = clock_.admit(s.utime)) {
    ignored_ = "status " + std::to_string(s.seq) + ": " + *reason;
    return std::nullopt;
  }
  if (pushing_) {
    const Push& push = pushes_.back();
    const double t = 1e-6 * static_cast<double>(s.utime - push.start_utime);
    if (t < push.duration && t >= 0.0) {
      const double scale = std::pow(std::sin(M_PI * t / push.duration), 2);
      return wrench(s, scale);
    }
    pushing_ = false;  // let go
    if (calibrated()) {
      calm_until_ = next_push_utime_;
      if (config_.person->stopsAfterPush(rng_)) stopped_ = true;
    } else {
      calm_until_ = s.utime + std::llround(config_.cooldown * 1e6);
    }
    return wrench(s, 0.0);
  }
  // Judged only once the motion has begun (a plan may be anchored a little in the future).
  if (s.mode != ArmMode::kTracking || !plan_ || s.plan_id != plan_->plan_id || s.utime < calm_until_ ||
      s.trajectory_time < 0.0) {
    return std::nullopt;
  }
  if (calibrated() ? (stopped_ || s.trajectory_time < first_push_time_)
                   : pushes_per_plan_[s.plan_id] >= config_.max_pushes_per_plan) {
    return std::nullopt;
  }
  // What the person sees: the arm now and where the plan takes it next.
  Eigen::VectorXd worst_q = s.q;
  double worst = cost(s.q);
  for (double dt = config_.lookahead_step; dt <= config_.lookahead + 1e-9; dt += config_.lookahead_step) {
    const Eigen::VectorXd q = plan_->trajectory.positionAt(s.trajectory_time + dt);
    const double c = cost(q);
    if (c > worst) {
      worst = c;
      worst_q = q;
    }
  }
  const bool judges_cost = !calibrated() || config_.stops_when_content;
  if (judges_cost && worst <= config_.acceptable_cost) return std::nullopt;
  if (calibrated()) {
    startCalibratedPush(s, worst);
  } else {
    startPush(s, worst_q, worst);
  }
  if (!pushing_) return std::nullopt;
  return wrench(s, 0.0);
}

void SimulatedHuman::startPush(const ArmStatus& s, const Eigen::VectorXd& worst_q, double worst_cost) {
  Eigen::Matrix<double, 6, 1> u = bestDirection(worst_q);
  if (u.isZero()) return;  // nothing they could push for here
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int k = 0; k < 6; ++k) u[k] += (1.0 - config_.skill) * normal(rng_);
  u.normalize();
  const double magnitude = config_.force * std::max(0.0, 1.0 + config_.magnitude_noise * normal(rng_));
  beginPush(s, magnitude * u.head<3>(), magnitude * config_.lever * u.tail<3>(), worst_cost, config_.push_duration);
}

void SimulatedHuman::beginPush(const ArmStatus& s, const Eigen::Vector3d& force, const Eigen::Vector3d& torque, double cost,
                               double duration) {
  Push push;
  push.start_utime = s.utime;
  push.plan_id = s.plan_id;
  push.force = force;
  push.torque = torque;
  push.cost = cost;
  push.duration = duration;
  pushes_.push_back(push);
  ++pushes_per_plan_[s.plan_id];
  pushing_ = true;
}

std::optional<Eigen::VectorXd> SimulatedHuman::intendedTorque(double peak_time) {
  const PersonModel& person = *config_.person;
  const double sign = config_.deformation_mu > 0.0 ? 1.0 : -1.0;  // displacement x = sign(μ)·u
  if (config_.accidental) {
    const Eigen::VectorXd direction = person.accidentDirection(rng_);
    return sign * direction * person.magnitude("accident", direction, rng_);
  }
  const Trajectory& plan = plan_->trajectory;
  const std::optional<int> start = deformation_->windowStart(plan, peak_time);
  if (!start) return std::nullopt;  // too near the end for a correction to deform anything
  const int n = features_.model().dof();
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n), gi(n);
  std::string intended;
  double strongest = -1.0;
  for (const auto& [feature, weight] : terms_) {
    WindowedFeature windowed(*feature, features_.kinematics(), plan.waypoints, *start, *deformation_);
    windowed.value(Eigen::VectorXd::Zero(n), gi);
    g += weight * gi;
    if (std::abs(weight) * gi.norm() > strongest) {
      strongest = std::abs(weight) * gi.norm();
      intended = feature->name();
    }
  }
  if (!(g.norm() > 1e-12)) return std::nullopt;  // nothing they could push for here
  const Eigen::VectorXd direction = person.correctionDirection(intended, -sign * g, rng_);
  return sign * direction * person.magnitude(intended, direction, rng_);
}

void SimulatedHuman::startCalibratedPush(const ArmStatus& s, double worst_cost) {
  const double gap = config_.person->gap(rng_);
  const PersonPopulation& population = config_.person->population();
  const double duration = std::max(0.1, std::min(population.push_duration, gap - population.release_margin));
  // The estimator deforms the plan after the push's peak sample: aim at that window.
  const std::optional<Eigen::VectorXd> u = intendedTorque(s.trajectory_time + 0.5 * duration);
  if (!u) return;
  // The hand wrench whose joint torque is closest to u: Jᵀw = u in least squares.
  fk_.update(s.q);
  const int link = features_.model().findLink(config_.link);
  fk_.worldPointJacobian(link, fk_.linkPose(link) * config_.point, jacobian_);
  const Eigen::Matrix<double, 6, 1> w = jacobian_.transpose().colPivHouseholderQr().solve(*u);
  next_push_utime_ = s.utime + std::llround(gap * 1e6);
  beginPush(s, w.head<3>(), w.tail<3>(), worst_cost, duration);
}

TimedWrench SimulatedHuman::wrench(const ArmStatus& s, double scale) {
  const Push& push = pushes_.back();
  TimedWrench w;
  w.utime = s.utime;
  w.seq = seq_++;
  w.link = config_.link;
  w.point = config_.point;
  w.force = scale * push.force;
  w.torque = scale * push.torque;
  w.duration = config_.wrench_hold;
  return w;
}

}  // namespace phri
