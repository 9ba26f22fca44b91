#pragma once
/// @file
/// The whole phri system in one process, in lockstep: the same service classes as the
/// production processes, wired as services/*/main.cpp wire them, without LCM.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <phri/driver/torque_monitor.hpp>
#include <phri/experiment/experiment_setup.hpp>
#include <phri/inference/estimator_node.hpp>
#include <phri/inference/learner_node.hpp>
#include <phri/planning/planner_node.hpp>
#include <phri/sim/simulated_arm.hpp>
#include <phri/sim/simulated_human.hpp>

namespace phri {

struct ClosedLoopConfig {
  /// Hypothesis spaces to estimate β̂ for, one BetaEstimatorNode each (the offline experiment
  /// scores every push for every subset; the online loop has one).
  std::vector<std::vector<std::string>> estimators;
  /// Learn from estimators[0] (θ-learner → planner); false: the robot tracks its first plan.
  bool learn = true;
  LearningMethod method = LearningMethod::kAdaptive;
  /// Which P(r = 1) drives the adaptive update (inference.yaml's relevance.mode by default).
  std::optional<RelevanceMode> relevance_mode;
  /// Estimate the task's other learnable features as candidates and record the θ-learner's
  /// misspecification verdicts; with accept_suggestions the robot accepts the suggestion
  /// whenever an alarm names one, as an operator following the alarm would: the feature joins
  /// θ̂, the estimator and the planner, and a later alarm over the grown space may add another.
  bool suggest = false;
  bool accept_suggestions = false;
  SimulatedHumanConfig human;
  /// The person judges (and may push) only from this trajectory time of the first plan on, s.
  double human_from = 0.0;
  uint64_t sensor_seed = 1;   ///< the arm's torque-sensor noise
  /// Stop once this many pushes have been estimated (0: no limit) and the push has ended.
  int stop_after_estimates = 0;
  /// Stop once a calibrated person has stopped correcting and their last push has been
  /// estimated (the offline experiment: nothing more can happen in the trial).
  bool stop_when_person_stops = false;
  double max_sim_time = 60.0; ///< s, a guard; a normal run ends when the plan's goal time passes
  double settle = 0.5;        ///< s simulated after the goal time (the arm arrives)
};

/// One push as the estimators saw it: the BetaReport of each configured hypothesis space.
struct LoopPush {
  std::vector<BetaReport> reports;  ///< per ClosedLoopConfig::estimators entry
  double start_time = 0.0;          ///< trajectory time the monitor's push began, s
  double duration = 0.0;            ///< s from the monitor's start to its end event
  /// The θ-learner's relevance posterior after this push, per learned feature (NaN: not
  /// converged, or not learning)
  Eigen::VectorXd p_sequential;
  /// The misspecification monitor after this push (learning runs with a counted push).
  std::optional<MisspecificationVerdict> verdict;
};

struct LoopRecord {
  std::vector<LoopPush> pushes;
  std::vector<ThetaState> thetas;           ///< initial θ̂, then every change
  std::vector<SimulatedHuman::Push> human_pushes;
  Trajectory executed;                      ///< the arm's measured q at the task's waypoint times
  std::optional<TimedPlan> first_plan;
  int plans = 0;                            ///< plans made and delivered to the arm (copies sent again not counted)
  int plan_refusals = 0;                    ///< plans the arm refused
  int replan_failures = 0;                  ///< replans the planner could not make usable
  double sim_time = 0.0;                    ///< s simulated
  double wall_time = 0.0;                   ///< s of wall clock
  double planning_time = 0.0;               ///< s of wall clock inside the planner
  bool reached_goal = false;                ///< the task's goal time passed while tracking
  std::vector<std::string> accepted_features;  ///< accepted from the monitor's suggestions, in order
  bool arm_stopped = false;                 ///< the arm latched its e-stop (the overspeed stop)
};

/// Lockstep composition of the system of Bobu et al. (2018), "Online Learning User Study":
/// the arm steps at its physics rate; at the status rate its ARM_STATUS goes to the planner,
/// the torque monitor and the simulated person; an INTERACTION goes to the β-estimator(s),
/// a BetaReport to the θ-learner, a changed θ̂ to the planner, and every plan to the arm, the
/// person and the estimators — the message flow of the services, in the order a status tick
/// would deliver it. The planner's compute time counts as zero simulated time (the arm waits for
/// it), unlike the real-time system where the arm moves on for 0.3–0.9 s while it replans.
/// The planner's heartbeat (which feeds the arm's watchdog) is sent every simulated second.
/// Deterministic: the seeds of the person and of the sensor fix every number.
class ClosedLoop {
 public:
  /// `setup` must outlive the loop. Throws InputError for an unknown feature.
  ClosedLoop(const ExperimentSetup& setup, ClosedLoopConfig config);
  ~ClosedLoop();

  /// Runs from the arm at rest at the task's start until the goal time has passed (plus
  /// `settle`), the estimate limit is reached, or max_sim_time.
  LoopRecord run();

 private:
  void deliver(const TimedPlan& plan, LoopRecord& record);
  void handle(const PlannerNode::Result& result, LoopRecord& record);
  /// The robot's hypothesis space grows by `feature`: learner, estimator[0] and planner.
  void accept(const std::string& feature, LoopRecord& record);

  const ExperimentSetup& setup_;
  ClosedLoopConfig config_;
  std::unique_ptr<SimulatedArm> arm_;
  std::unique_ptr<TorqueMonitor> monitor_;
  std::unique_ptr<SimulatedHuman> human_;
  std::vector<BetaEstimatorNode> estimators_;
  std::unique_ptr<ThetaLearnerNode> learner_;
  std::unique_ptr<PlannerNode> planner_;
};

/// The initial θ̂ of a learner over `known` (theta_learner.yaml's values by name, else 0).
Eigen::VectorXd initialTheta(const ExperimentSetup& setup, const std::vector<std::string>& known);

}  // namespace phri
