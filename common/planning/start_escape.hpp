#pragma once
/// @file
/// A way out of the safety margin for a plan whose start is inside it. A person may press the
/// arm toward the table and let go there, or a simulated arm may sink into a table it cannot
/// touch. A planner that refused every such start would leave the arm holding there for good,
/// so the plan's first segment leaves the margin instead, never closer to anything than the
/// start was, and the rest of the plan keeps the margin as always.

#include <Eigen/Core>
#include <optional>
#include <string>

#include <phri/planning/collision.hpp>

namespace phri {

struct StartEscape {
  Eigen::VectorXd to;          ///< waypoint 1: clear of every margin plus the buffer
  double scene_margin = 0.0;   ///< what segment 0 keeps: the start's own clearance, less 0.1 mm
  double self_margin = 0.0;
};

/// Gauss–Newton steps on the signed distances of the pairs inside their margin (margin +
/// buffer the target): each the least-norm joint change, damped, that brings them there,
/// within the joint limits and `max_step` per joint (one segment at the velocity limits).
/// Then conservative advancement along start → to at the start's own clearance. Empty, with
/// `why`, when the start is deeper than `max_depth` below its margin, when no such motion
/// within one segment leaves the margin, or when the motion comes closer than the start.
std::optional<StartEscape> escapeFromMargin(CollisionChecker& checker, const Eigen::VectorXd& start, double scene_margin,
                                            double self_margin, double buffer, double max_depth,
                                            const Eigen::VectorXd& max_step, std::string& why);

}  // namespace phri
