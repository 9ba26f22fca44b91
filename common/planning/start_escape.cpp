#include <phri/planning/start_escape.hpp>

#include <Eigen/Cholesky>
#include <algorithm>
#include <vector>

namespace phri {

std::optional<StartEscape> escapeFromMargin(CollisionChecker& checker, const Eigen::VectorXd& start, double scene_margin,
                                            double self_margin, double buffer, double max_depth,
                                            const Eigen::VectorXd& max_step, std::string& why) {
  const Clearance at_start = checker.clearance(start);
  if (at_start.scene < scene_margin - max_depth || at_start.self < self_margin - max_depth) {
    why = "deeper than " + std::to_string(max_depth) + " m below the margin";
    return std::nullopt;
  }
  const RobotModel& robot = checker.robot();
  const int dof = static_cast<int>(start.size());
  Eigen::VectorXd q = start;
  const auto target = [&](int pair) { return (checker.pairs()[pair].self() ? self_margin : scene_margin) + buffer; };
  std::vector<Contact> contacts;
  for (int iteration = 0; iteration < 20; ++iteration) {
    checker.contacts(q, contacts, true);
    std::vector<const Contact*> inside;
    for (const Contact& c : contacts) {
      if (c.distance < target(c.pair)) inside.push_back(&c);
    }
    if (inside.empty()) break;
    // Least-norm Δ with G Δ = r for the pairs inside (r: each pair's shortfall, with 1 mm to
    // spare), damped so that nearly parallel gradients do not ask for a large motion.
    const int m = static_cast<int>(inside.size());
    Eigen::MatrixXd G(m, dof);
    Eigen::VectorXd r(m);
    for (int i = 0; i < m; ++i) {
      G.row(i) = inside[i]->gradient.transpose();
      r[i] = target(inside[i]->pair) + 1e-3 - inside[i]->distance;
    }
    const Eigen::MatrixXd GGt = G * G.transpose() + 1e-6 * Eigen::MatrixXd::Identity(m, m);
    q += G.transpose() * GGt.ldlt().solve(r);
    for (int j = 0; j < dof; ++j) {
      q[j] = robot.movableJoint(j).limits.clamp(std::clamp(q[j], start[j] - max_step[j], start[j] + max_step[j]));
    }
  }
  const Clearance at_end = checker.clearance(q);
  if (at_end.scene < scene_margin + buffer || at_end.self < self_margin + buffer) {
    why = "no motion within one segment leaves it";
    return std::nullopt;
  }
  StartEscape escape;
  escape.to = q;
  escape.scene_margin = std::min(scene_margin, at_start.scene - 1e-4);
  escape.self_margin = std::min(self_margin, at_start.self - 1e-4);
  CollisionChecker::MotionCheckOptions motion;
  motion.scene_margin = escape.scene_margin;
  motion.self_margin = escape.self_margin;
  if (!checker.checkMotion(start, q, 0.0, motion).clear) {
    why = "the way out comes closer than the start";
    return std::nullopt;
  }
  return escape;
}

}  // namespace phri
