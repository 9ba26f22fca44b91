#pragma once
/// @file
/// Config files (YAML) of the three physical-loop services: phri-arm-sim, phri-torque-monitor
/// and phri-human-sim. deploy/config/*.yaml are the documented examples; each struct's visit()
/// names the file's keys (formats/config_reader.hpp reads them), errors name the file and key.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <phri/driver/torque_monitor.hpp>
#include <phri/messages/channels.hpp>
#include <phri/robot/robot_model.hpp>
#include <phri/sim/simulated_arm.hpp>
#include <phri/sim/simulated_human.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/schema.hpp>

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
  /// `auth_key_file:` when set, only TRAJECTORY and ESTOP releases with a valid, fresh, new
  /// command_auth_t tag under this key are executed (bus/command_auth.hpp, docs/security.md).
  std::string auth_key_file;
  double auth_max_age = 2.0;  ///< s a signed command's utime may differ from the arm's clock
  /// `state_file:` when set, where the arm is (sim/arm_rest.hpp), saved every 0.1 s of sim time: a
  /// restarted simulator starts there, its clock going on, instead of at `initial_q`.
  std::string state_file;
  Channels channels;

  /// "realtime" | "lockstep"; throws InputError naming `where` otherwise.
  static Clock parseClock(const std::string& text, const std::string& where);
  static std::shared_ptr<const RobotModel> loadRobot(const std::string& urdf_path);

  template <class V>
  void visit(V& v) {
    using namespace schema;
    v.file("robot", robot, loadRobot, required());
    const int n = robot ? robot->dof() : -1;  // every per-joint list has one value per joint
    v("initial_q", arm.initial_q, required() & size(n));
    v.parsed("clock", clock, parseClock);
    v("time_scale", time_scale, positive());
    v("run_for", run_for, nonNegative());
    v("physics_rate", arm.physics_rate, positive());
    v("status_rate", arm.status_rate, positive());
    v.require(arm.status_rate <= arm.physics_rate, "status_rate", "must not exceed physics_rate");
    v("channel_prefix", channels.prefix);
    v.path("auth_key_file", auth_key_file);
    v.path("state_file", state_file);
    v("auth_max_age", auth_max_age, positive());
    v("gravity", arm.physics.gravity);  // the controller compensates the same (the loader copies it)
    v.section("joints", [&](V& s) {
      s("damping", arm.physics.damping, nonNegative() & size(n));
      s("friction", arm.physics.friction, nonNegative() & size(n));
      s("friction_smoothing", arm.physics.friction_smoothing, positive());
      s("limits", arm.physics.joint_limits);
    });
    v.section("control", [&](V& s) {
      s("stiffness", arm.control.stiffness, nonNegative() & size(n));
      s("damping", arm.control.damping, nonNegative() & size(n));
      s("gravity_compensation", arm.control.gravity_compensation);
      s("damping_feedforward", arm.control.damping_feedforward);
      s("acceleration_feedforward_window", arm.control.acceleration_feedforward_window, nonNegative());
      s("stable_pd", arm.stable_pd);
    });
    v.section("safety", [&](V& s) {
      ArmControllerConfig& c = arm.control;
      s("max_start_deviation", c.max_start_deviation, positive());
      s("max_start_delay", c.max_start_delay, nonNegative());
      s("limit_margin", c.limit_margin, nonNegative());
      s("velocity_scale", c.velocity_scale, positive() & atMost(1.0));
      s("velocity_governor", c.velocity_governor, nonNegative() & atMost(1.0));
      s("watchdog_timeout", c.watchdog_timeout, nonNegative());
      s("velocity_brake", c.velocity_brake, nonNegative());
      s("overspeed_stop", c.overspeed_stop, nonNegative());
      s("overspeed_time", c.overspeed_time, nonNegative());
      s.require(c.overspeed_stop == 0.0 || c.overspeed_stop > 1.0, "overspeed_stop",
                "must be 0 (off) or above 1 (× the velocity limit), or it stops an arm moving within its limits");
      s("start_guard", c.start_guard, nonNegative());
      s("max_plan_age", c.max_plan_age, nonNegative());
      s("commander", commander, nonEmpty());
    });
    v.section("test_faults", [&](V& s) {  // contract breaches for testing phri driver-check only
      s("ignore_plan_limits", arm.control.test_faults.ignore_plan_limits);
      s("flip_torque_sign", arm.control.test_faults.flip_torque_sign);
    });
    v.section("sensor", [&](V& s) {
      s("noise", arm.sensor_noise, nonNegative() & size(n));
      s("bias", arm.sensor_bias, size(n));
      s("measured_noise", arm.measured_noise, nonNegative() & size(n));
      s("seed", arm.seed);
    });
  }
};

struct TorqueMonitorServiceConfig {
  std::string source;
  int dof = 7;  ///< the number of thresholds
  TorqueMonitorConfig monitor;
  Channels channels;

  template <class V>
  void visit(V& v) {
    v("channel_prefix", channels.prefix);
    monitor.visit(v);
  }
};

/// What the person wants and what the robot is said to know: a preset's, or the file's own
/// top-level keys over it. Absent keys leave the preset's (or the default) in place.
struct HumanObjective {
  std::optional<std::map<std::string, double>> theta_star;
  std::optional<double> acceptable_cost;
  std::optional<std::vector<std::string>> robot_knows;

  template <class V>
  void visit(V& v) {
    v("theta_star", theta_star);
    v("acceptable_cost", acceptable_cost);
    v("robot_knows", robot_knows);
  }
};

struct HumanSimServiceConfig {
  std::string source;
  Task task;
  std::string preset;                     ///< the paper's task it stands for, may be empty
  std::map<std::string, HumanObjective> presets;
  HumanObjective objective;               ///< the file's top-level theta_star, acceptable_cost, robot_knows
  std::vector<std::string> robot_knows;   ///< for the log: the features the robot is given
  SimulatedHumanConfig human;
  std::string people_path;                ///< the people file of a calibrated person
  Channels channels;

  template <class V>
  void visit(V& v) {
    v.file("task", task, loadTask, schema::required());
    v("channel_prefix", channels.prefix);
    v("preset", preset);
    v("presets", presets);
    objective.visit(v);
    human.visit(v);
    v.path("people", people_path);
  }
};

/// Each loader merges `overrides` ("key=value", ConfigDocument) into the file before reading it.
ArmSimServiceConfig loadArmSimConfig(const std::string& path, const std::vector<std::string>& overrides = {});
TorqueMonitorServiceConfig loadTorqueMonitorConfig(const std::string& path, const std::vector<std::string>& overrides = {});
/// An experiment runs every task's person from one file with "preset=NAME".
HumanSimServiceConfig loadHumanSimConfig(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace phri
