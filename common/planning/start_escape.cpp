#include <phri/planning/start_escape.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include <phri/planning/ipopt_solver.hpp>

namespace phri {
namespace {

/// The ℓ1 shortfall of every measured pair below its target. A way out aims 1 mm past margin +
/// buffer, so that it ends clear of them and not just short of them.
class EscapeMerit {
 public:
  EscapeMerit(CollisionChecker& checker, double scene_target, double self_target)
      : checker_(checker), scene_target_(scene_target), self_target_(self_target) {}

  double target(int pair) const { return checker_.pairs()[pair].self() ? self_target_ : scene_target_; }

  /// Σ max(0, target − distance) over the pairs within the checker's reach (every target is
  /// inside it), with their contacts in `contacts`.
  double at(const Eigen::VectorXd& q, std::vector<Contact>& contacts, bool with_gradients) {
    checker_.contacts(q, contacts, with_gradients);
    double sum = 0.0;
    for (const Contact& c : contacts) sum += std::max(0.0, target(c.pair) - c.distance);
    return sum;
  }

 private:
  CollisionChecker& checker_;
  double scene_target_, self_target_;
};

/// One segment of the way out from `from`: a trust-region ℓ1 SQP on the pairs' linearised
/// distances (the planner's own collision model, TrajOpt section 3, on one configuration).
/// Each QP: min ½ε‖Δ‖² + Σ s_i  s.t.  d_i + g_iᵀΔ + s_i ≥ target_i,  d_i + g_iᵀΔ ≥ floor_i,
/// s ≥ 0, Δ within the trust box, `max_step` of `from` and the joint limits. A step is taken
/// when the measured shortfall falls and no pair goes below its floor (the segment start's own
/// clearance); else the box halves. Unlike a Gauss–Newton step clamped per joint, its
/// direction respects the box, and pairs not yet inside are kept from being pushed in.
Eigen::VectorXd stepOut(CollisionChecker& checker, EscapeMerit& merit, const Eigen::VectorXd& from,
                        const Clearance& floors, const Eigen::VectorXd& max_step, IpoptSolver& solver) {
  const RobotModel& robot = checker.robot();
  const int dof = static_cast<int>(from.size());
  const auto floor = [&](int pair) { return checker.pairs()[pair].self() ? floors.self : floors.scene; };
  Eigen::VectorXd q = from;
  std::vector<Contact> contacts, trial_contacts;
  double shortfall = merit.at(q, contacts, true);
  double trust = max_step.minCoeff();
  SparseQp qp;
  for (int iteration = 0; iteration < 40 && shortfall > 0.0 && trust > 1e-4; ++iteration) {
    const int m = static_cast<int>(contacts.size());
    qp.reset(dof + m);
    for (int j = 0; j < dof; ++j) {
      qp.h_rows.push_back(j), qp.h_cols.push_back(j), qp.h_values.push_back(1e-3);
      const JointLimits& limits = robot.movableJoint(j).limits;
      const double lower = std::max({from[j] - max_step[j], q[j] - trust, limits.has_position_limits ? limits.lower : -2e19});
      const double upper = std::min({from[j] + max_step[j], q[j] + trust, limits.has_position_limits ? limits.upper : 2e19});
      qp.x_lower[j] = lower - q[j];
      qp.x_upper[j] = std::max(upper - q[j], qp.x_lower[j]);
    }
    std::vector<std::pair<int, double>> row;
    for (int i = 0; i < m; ++i) {
      const Contact& c = contacts[i];
      qp.c[dof + i] = 1.0;
      qp.x_lower[dof + i] = 0.0;
      row.clear();
      for (int j = 0; j < dof; ++j) row.push_back({j, c.gradient[j]});
      qp.addRow(row, std::min(0.0, floor(c.pair) - c.distance), 2e19);
      row.push_back({dof + i, 1.0});
      qp.addRow(row, merit.target(c.pair) - c.distance, 2e19);
    }
    const IpoptOutcome solved = solver.solve(qp, Eigen::VectorXd::Zero(dof + m));
    if (!solved.solved) {
      trust *= 0.5;
      continue;
    }
    const double predicted = shortfall - solved.x.tail(m).sum();
    const Eigen::VectorXd trial = q + solved.x.head(dof);
    const double trial_shortfall = merit.at(trial, trial_contacts, true);
    const Clearance trial_clearance = checker.clearance(trial);
    const bool kept_floors = trial_clearance.scene >= floors.scene && trial_clearance.self >= floors.self;
    if (kept_floors && predicted > 0.0 && shortfall - trial_shortfall > 0.1 * predicted) {
      q = trial;
      shortfall = trial_shortfall;
      contacts.swap(trial_contacts);
      trust = std::min(2.0 * trust, max_step.maxCoeff());
    } else {
      trust *= 0.5;
    }
  }
  return q;
}

}  // namespace

std::optional<StartEscape> escapeFromMargin(CollisionChecker& checker, const Eigen::VectorXd& start, double scene_margin,
                                            double self_margin, double buffer, const EscapeLimits& limits,
                                            std::string& why) {
  Clearance at = checker.clearance(start);
  if (at.scene < scene_margin - limits.max_depth || at.self < self_margin - limits.max_depth) {
    why = fmt::format("deeper than {:.3f} m below the margin", limits.max_depth);
    return std::nullopt;
  }
  const double scene_target = scene_margin + buffer, self_target = self_margin + buffer;
  EscapeMerit merit(checker, scene_target + 1e-3, self_target + 1e-3);
  std::vector<Contact> contacts;
  double shortfall = merit.at(start, contacts, false);
  // A capsule whose axis is outside an obstacle has one way out: away from the obstacle's
  // nearest point to the axis. Once the axis is inside, the nearest face may be the far one
  // (under the table), so that start is refused rather than guessed.
  for (const Contact& c : contacts) {
    const CollisionPair& pair = checker.pairs()[c.pair];
    if (!pair.self() && c.distance <= -checker.shapes()[pair.shape].radius) {
      why = fmt::format("{} is {:.3f} m inside, past the capsule's axis, where which way is out is unknown",
                        checker.describe(c.pair), -c.distance);
      return std::nullopt;
    }
  }
  IpoptSolver solver;
  StartEscape escape;
  Eigen::VectorXd q = start;
  while (at.scene < scene_target || at.self < self_target) {
    if (static_cast<int>(escape.segments.size()) == limits.max_segments) {
      why = fmt::format("no motion within {} segment{} leaves it ({:.4f} m short)", limits.max_segments,
                        limits.max_segments == 1 ? "" : "s", shortfall);
      return std::nullopt;
    }
    EscapeSegment segment;
    segment.scene_margin = std::min(scene_margin, at.scene - 1e-4);
    segment.self_margin = std::min(self_margin, at.self - 1e-4);
    const Clearance floors{segment.scene_margin, segment.self_margin};
    segment.to = stepOut(checker, merit, q, floors, limits.max_step, solver);
    const double next_shortfall = merit.at(segment.to, contacts, false);
    const Clearance next = checker.clearance(segment.to);
    const bool out = next.scene >= scene_target && next.self >= self_target;
    if (!out && shortfall - next_shortfall < 1e-3) {
      why = fmt::format("segment {} of the way out gains less than 1 mm ({:.4f} m short)", escape.segments.size(),
                        next_shortfall);
      return std::nullopt;
    }
    CollisionChecker::MotionCheckOptions motion;
    motion.scene_margin = segment.scene_margin;
    motion.self_margin = segment.self_margin;
    if (!checker.checkMotion(q, segment.to, 0.0, motion).clear) {
      why = fmt::format("segment {} of the way out comes closer than its start", escape.segments.size());
      return std::nullopt;
    }
    q = segment.to;
    at = next;
    shortfall = next_shortfall;
    escape.segments.push_back(std::move(segment));
  }
  return escape;
}

}  // namespace phri
