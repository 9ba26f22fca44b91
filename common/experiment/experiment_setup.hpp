#pragma once
/// @file
/// The production configuration of every service, loaded once from the deploy/config files the
/// services read, for experiments that compose those services in one process.

#include <map>
#include <string>
#include <vector>

#include <phri/config/inference_config.hpp>
#include <phri/config/inference_service_config.hpp>
#include <phri/config/planner_service_config.hpp>
#include <phri/config/sim_config.hpp>
#include <phri/task/task_file.hpp>

namespace phri {

/// What an experiment needs from the deploy tree. Every field is the value a service would run
/// with, except where an experiment must differ and says so: the task (one task file for all
/// services, e.g. deploy/tasks/study.yaml), the arm's initial posture (the task's start) and
/// the relevance model (the experiment's own, when given).
struct ExperimentSetup {
  Task task;                              ///< the task every service uses
  std::string task_path;
  SimulatedArmConfig arm;                 ///< arm_sim.yaml, initial_q = task start
  TorqueMonitorConfig monitor;            ///< torque_monitor.yaml
  SimulatedHumanConfig human;             ///< human_sim.yaml, without its preset's objective
  std::string human_config_path;          ///< to load the paper's task presets from
  InferenceConfig inference;              ///< inference.yaml (+ the relevance model override)
  double deformation_mu = 0.01;           ///< beta_estimator.yaml's: the simulator's torque sign
  int remembered_plans = 8;               ///< beta_estimator.yaml
  /// theta_learner.yaml's initial θ̂ by feature; a feature it does not name starts at 0.
  std::map<std::string, double> learner_initial_theta;
  /// planner.yaml's, with the task's `planner:` section, its initial_theta in this task's order
  /// and no state file.
  PlannerNodeOptions planner;

  /// The person of one of human_sim.yaml's presets (θ*, acceptable cost, what the robot knows).
  HumanSimServiceConfig preset(const std::string& name) const;
  /// The population of a calibrated person (participants draw their traits from it), or null
  /// for the wrench person.
  const PersonPopulation* calibratedPopulation() const {
    return human.style == PersonStyle::kCalibrated && human.person ? &human.person->population() : nullptr;
  }
  /// Index of a task feature; throws InputError naming `where` when absent.
  int featureIndex(const std::string& name, const std::string& where) const;
};

/// Loads the services' configs from `config_dir` (arm_sim.yaml, torque_monitor.yaml,
/// human_sim.yaml, beta_estimator.yaml, theta_learner.yaml, planner.yaml and the inference
/// config they name) with `task_path` in place of their task. `relevance_path` (may be empty)
/// replaces the inference config's relevance model. Throws InputError naming the file.
ExperimentSetup loadExperimentSetup(const std::string& config_dir, const std::string& task_path,
                                    const std::string& relevance_path);

}  // namespace phri
