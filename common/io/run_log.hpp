#pragma once
/// @file
/// A recorded run (an lcm-logger file of the service graph) read back as typed messages.

#include <string>
#include <vector>

#include "inference/estimator_node.hpp"
#include "inference/learner_node.hpp"
#include "io/sim_config.hpp"
#include "sim/arm_types.hpp"

namespace phri {

/// The messages of one run that describe what the arm did and what it learned, in log order.
struct RunLog {
  std::vector<ArmStatus> arm;        ///< ARM_STATUS
  std::vector<TimedPlan> plans;      ///< TRAJECTORY
  std::vector<BetaReport> estimates; ///< BETA_ESTIMATE
  std::vector<ThetaState> thetas;    ///< THETA (republished ones included)
  int undecodable = 0;               ///< messages on those channels that failed to decode or validate
};

/// Reads `path` (an LCM log); `dof` is the arm's joint count, `channels` the run's channel
/// prefix. Messages on other channels are skipped; malformed ones are counted, not fatal.
/// Throws InputError naming `path` when it cannot be read as an LCM log.
RunLog readRunLog(const std::string& path, int dof, const Channels& channels = {});

}  // namespace phri
