#pragma once
/// @file
/// Where the simulated arm was when its process last ran, so that a restarted phri-arm-sim
/// finds the arm where it stopped and its clock going on from there, as a real arm and its
/// driver's clock would be after a driver restart (a kill -9 of the simulator otherwise puts
/// the arm back at `initial_q` and, faster than real time, its clock seconds behind the one
/// every other service has heard). Kept in the simulator's `state_file`.

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace phri {

struct ArmRest {
  int64_t utime = 0;  ///< µs, the simulated clock at the last save
  Eigen::VectorXd q;  ///< rad
};

/// The state file's JSON text.
std::string armRestText(const ArmRest& rest);
/// Reads `path`; throws InputError naming it when it is not a rest state of an arm with `dof`
/// joints (malformed JSON, wrong size, non-finite or negative values).
ArmRest readArmRest(const std::string& path, int dof);

/// The simulated clock's start for a restart: the wall clock `wall_utime`, or just after the
/// rest's utime when that is later (a faster-than-real-time clock ran ahead of the wall), so
/// that no reader takes the restarted arm's statuses for old ones.
int64_t restartUtime(const ArmRest& rest, int64_t wall_utime, int64_t status_period_us);

}  // namespace phri
