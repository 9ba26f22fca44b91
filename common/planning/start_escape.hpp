#pragma once
/// @file
/// A way out of the safety margin for a plan whose start is inside it. A person may press the
/// arm toward the table and let go there, or a simulated arm may sink into a table it cannot
/// touch. A planner that refused every such start would leave the arm holding there for good,
/// so the plan's first segments leave the margin instead, each never closer to anything than
/// its own start, and the rest of the plan keeps the margin as always.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include <phri/planning/collision.hpp>

namespace phri {

/// One segment of a way out: where it ends, and the margins it keeps on the way there (its
/// start's own clearance, less 0.1 mm, where that is below the plan's margins).
struct EscapeSegment {
  Eigen::VectorXd to;
  double scene_margin = 0.0;
  double self_margin = 0.0;
};

/// Waypoints 1…k of the plan: the last is clear of every margin plus the buffer.
struct StartEscape {
  std::vector<EscapeSegment> segments;
};

struct EscapeLimits {
  double max_depth = 0.1;     ///< m below a margin; deeper starts are refused
  int max_segments = 1;       ///< segments the way out may take
  Eigen::VectorXd max_step;   ///< per joint and segment: one segment at the velocity limits
};

/// Per segment, trust-region ℓ1 QP steps (Ipopt) on the linearised signed distances of every
/// measured pair: the shortfall below margin + buffer falls, no pair goes below the segment
/// start's clearance, within the joint limits and `max_step` of the segment's start.
/// Conservative advancement then checks the segment at its start's own clearance. Empty, with `why`, when
/// the start is deeper than `max_depth` below its margin, when a robot capsule's axis is inside
/// an obstacle (which way is out is unknown there), when a segment gains less than 1 mm
/// (the pairs' gradients hold each other), when `max_segments` do not leave the margin, or when
/// a segment comes closer than its start.
std::optional<StartEscape> escapeFromMargin(CollisionChecker& checker, const Eigen::VectorXd& start, double scene_margin,
                                            double self_margin, double buffer, const EscapeLimits& limits,
                                            std::string& why);

}  // namespace phri
