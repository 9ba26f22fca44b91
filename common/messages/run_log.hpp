#pragma once
/// @file
/// One recorded run as plain values (read from an lcm-logger file by bus/run_log_reader.hpp).

#include <vector>

#include <phri/messages/arm.hpp>
#include <phri/messages/beta_estimate.hpp>
#include <phri/messages/interaction.hpp>
#include <phri/messages/misspecification.hpp>
#include <phri/messages/theta.hpp>

namespace phri {

/// The messages of one run that describe what the arm did and what it learned, in log order.
struct RunLog {
  std::vector<ArmStatus> arm;        ///< ARM_STATUS
  std::vector<TimedPlan> plans;      ///< TRAJECTORY, one per plan id (copies sent again left out)
  std::vector<BetaReport> estimates; ///< BETA_ESTIMATE
  std::vector<ThetaState> thetas;    ///< THETA (republished ones included)
  std::vector<InteractionEvent> interactions;  ///< INTERACTION (every phase of every push)
  std::vector<MisspecificationReport> verdicts;  ///< MISSPECIFICATION
  int undecodable = 0;               ///< messages on those channels that failed to decode or validate
};

}  // namespace phri
