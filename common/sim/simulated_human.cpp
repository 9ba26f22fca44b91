#include "sim/simulated_human.hpp"

#include <fmt/format.h>

#include <cmath>

#include "util/error.hpp"

namespace phri {
namespace {

constexpr double kStep = 1e-5;  // central differences in position (m) and rotation (rad)

}  // namespace

SimulatedHuman::SimulatedHuman(const FeatureSet& features, SimulatedHumanConfig config)
    : features_(features), config_(std::move(config)), rng_(config_.seed) {
  const char* where = "simulated human";
  if (config_.theta_star.empty()) throw InputError(where, "theta_star names no feature");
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
}

double SimulatedHuman::cost(const FrameSample& sample) const {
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
    if (t < config_.push_duration && t >= 0.0) {
      const double scale = std::pow(std::sin(M_PI * t / config_.push_duration), 2);
      return wrench(s, scale);
    }
    pushing_ = false;  // let go
    calm_until_ = s.utime + std::llround(config_.cooldown * 1e6);
    return wrench(s, 0.0);
  }
  // Judged only once the motion has begun (a plan may be anchored a little in the future).
  if (s.mode != ArmMode::kTracking || !plan_ || s.plan_id != plan_->plan_id || s.utime < calm_until_ ||
      s.trajectory_time < 0.0 ||
      pushes_per_plan_[s.plan_id] >= config_.max_pushes_per_plan) {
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
  if (worst <= config_.acceptable_cost) return std::nullopt;
  startPush(s, worst_q, worst);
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
  Push push;
  push.start_utime = s.utime;
  push.plan_id = s.plan_id;
  push.force = magnitude * u.head<3>();
  push.torque = magnitude * config_.lever * u.tail<3>();
  push.cost = worst_cost;
  pushes_.push_back(push);
  ++pushes_per_plan_[s.plan_id];
  pushing_ = true;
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
