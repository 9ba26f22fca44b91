#pragma once
/// @file
/// Conversions between the arm-side LCM messages (ARM_STATUS, TRAJECTORY, HUMAN_WRENCH,
/// INTERACTION, ESTOP, HEARTBEAT) and phri's plain values. The one place in common/ that sees
/// these LCM types. Every incoming message is validated here: sizes, finiteness, ranges;
/// a bad one throws InputError("<channel>", "<one-line problem>") and changes nothing.

#include <phri/arm_status_t.hpp>
#include <phri/estop_t.hpp>
#include <phri/heartbeat_t.hpp>
#include <phri/human_wrench_t.hpp>
#include <phri/interaction_t.hpp>
#include <phri/trajectory_t.hpp>

#include <string>
#include <vector>

#include <phri/messages/arm.hpp>
#include <phri/messages/heartbeat.hpp>
#include <phri/messages/interaction.hpp>

namespace phri::lcmio {

/// ARM_STATUS from a status; `joint_names` sized like the status's vectors.
phri::arm_status_t toLcm(const ArmStatus& status, const std::vector<std::string>& joint_names);
/// A status from ARM_STATUS with `dof` joints (`channel` names it in errors).
ArmStatus fromLcm(const phri::arm_status_t& msg, int dof, const std::string& channel);

/// TRAJECTORY from a plan (θ̂ fields empty, theta_seq -1; for tools and tests).
phri::trajectory_t toLcm(const TimedPlan& plan, int64_t utime);
/// A plan from TRAJECTORY with `dof` joints. Checks sizes and finiteness; limits and timing
/// against the arm are the driver's to check (ArmController::offerPlan).
TimedPlan fromLcm(const phri::trajectory_t& msg, int dof, const std::string& channel);

phri::human_wrench_t toLcm(const TimedWrench& wrench);
TimedWrench fromLcm(const phri::human_wrench_t& msg, const std::string& channel);

phri::interaction_t toLcm(const InteractionEvent& event);
/// An event from INTERACTION with `dof` joints.
InteractionEvent fromLcm(const phri::interaction_t& msg, int dof, const std::string& channel);

/// What an ESTOP asks for.
struct EstopRequest {
  int64_t utime = 0;
  bool engage = true;
  std::string source, reason;
};
EstopRequest fromLcm(const phri::estop_t& msg, const std::string& channel);

/// A service's HEARTBEAT: a name of 1–128 characters, a known state, utime ≥ 0.
ServiceHeartbeat fromLcm(const phri::heartbeat_t& msg, const std::string& channel);
/// A HEARTBEAT of this process (`state` one of heartbeat_t::STATE_*).
phri::heartbeat_t makeHeartbeat(int64_t utime, const std::string& name, int8_t state, int64_t last_seq,
                                const std::string& detail);

}  // namespace phri::lcmio
