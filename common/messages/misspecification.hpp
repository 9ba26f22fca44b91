#pragma once
/// @file
/// The MISSPECIFICATION message (lcmtypes/misspecification_t.lcm) as a plain value: the
/// misspecification monitor's verdict after a push (inference/misspecification_monitor.hpp).

#include <cstdint>
#include <map>
#include <string>
#include <utility>

namespace phri {

/// What the monitor has gathered within the task (MisspecificationMonitor::evidence): the
/// θ-learner persists it with θ̂, so a restarted learner judges the task's pushes as one that
/// kept running would. Not published.
struct MisspecificationEvidence {
  /// Σρ and the pushes summed, per feature, over the task's evidence pushes.
  std::map<std::string, std::pair<double, int>> known_sums, candidate_sums;
  /// θ of each candidate that has learning gains, learned from 0 by eq. 14 over the task's
  /// counted pushes as if it had been known and every push relevant: where an accepted
  /// candidate starts (ThetaLearnerNode::acceptFeature). One number per candidate, however
  /// long the task.
  std::map<std::string, double> candidate_theta;
  /// θ̂ of each known feature before the task's first counted push: where accepting a candidate
  /// puts it back (ThetaLearnerNode::acceptFeature), the task's pushes being the candidate's.
  std::map<std::string, double> known_theta_before;
  int pushes = 0;           ///< converged pushes of the task so far
  int pushes_below = 0;     ///< the last of them in a row with every known posterior below alarm_below
  int pushes_in_doubt = 0;  ///< the same, below alarm_below_if_explained
  int evidence_pushes = 0;  ///< pushes summed in the sums above
};

/// The monitor's verdict after a push.
struct MisspecificationVerdict {
  bool alarm = false;
  /// The candidate that explains the task's pushes best, or "unexplained"; empty while fewer
  /// than one push has been seen.
  std::string suggestion;
  std::map<std::string, double> candidate_evidence;  ///< mean ρ per candidate over the evidence pushes
  std::map<std::string, double> known_evidence;      ///< mean ρ per known feature, same pushes
  /// Chance efficiency (ChanceEfficiency::of) of every feature in the two maps above: the
  /// suggestion is the candidate with the largest evidence / chance.
  std::map<std::string, double> chance;
  /// Consecutive pushes with every known posterior below the alarm's threshold: alarm_below_if_explained
  /// while a candidate is suggested, alarm_below otherwise (MisspecificationOptions).
  int pushes_below = 0;
  int evidence_pushes = 0;    ///< pushes the evidence is based on
  int pushes = 0;             ///< converged pushes of the task so far
};

/// A verdict as heard on MISSPECIFICATION: the push it follows and the verdict.
struct MisspecificationReport {
  int64_t utime = 0;            ///< utime of the β-estimate it follows, µs
  int64_t interaction_seq = 0;  ///< that push's INTERACTION seq
  MisspecificationVerdict verdict;
};

}  // namespace phri
