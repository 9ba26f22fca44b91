#pragma once
/// @file
/// Config files (YAML) of the three physical-loop services: phri-arm-sim, phri-torque-monitor
/// and phri-human-sim. deploy/config/*.yaml are the documented examples; errors name the file
/// and key.

#include <memory>
#include <string>
#include <vector>

#include <phri/driver/torque_monitor.hpp>
#include <phri/messages/channels.hpp>
#include <phri/robot/robot_model.hpp>
#include <phri/sim/simulated_arm.hpp>
#include <phri/sim/simulated_human.hpp>
#include <phri/task/task_file.hpp>

namespace phri {

struct ArmSimServiceConfig {
  std::string source;
  std::shared_ptr<const RobotModel> robot;
  SimulatedArmConfig arm;
  enum class Clock { kRealtime, kLockstep };
  Clock clock = Clock::kRealtime;
  /// Real-time clock only: simulated seconds per wall-clock second (> 1 runs faster than real
  /// time; every other service follows message utime, so the whole graph speeds up).
  double time_scale = 1.0;
  /// Sim seconds to run before exiting; 0 runs until a signal.
  double run_for = 0.0;
  /// Service name whose HEARTBEAT keeps the driver's watchdog fed (besides TRAJECTORY).
  std::string commander = "phri-planner";
  Channels channels;
};

struct TorqueMonitorServiceConfig {
  std::string source;
  int dof = 7;
  TorqueMonitorConfig monitor;
  Channels channels;
};

struct HumanSimServiceConfig {
  std::string source;
  Task task;
  std::string preset;                     ///< the paper's task it stands for, may be empty
  std::vector<std::string> robot_knows;   ///< for the log: the features the robot is given
  SimulatedHumanConfig human;
  std::string people_path;                ///< the people file of a calibrated person
  Channels channels;
};

ArmSimServiceConfig loadArmSimConfig(const std::string& path);
TorqueMonitorServiceConfig loadTorqueMonitorConfig(const std::string& path);
/// `preset`, when not empty, replaces the file's `preset:` (an experiment runs every task's
/// person from one file).
HumanSimServiceConfig loadHumanSimConfig(const std::string& path, const std::string& preset = "");

}  // namespace phri
