#pragma once
/// @file
/// The online user study of Bobu et al. (2018), "Online Learning User Study", with simulated
/// people: within subjects, learning method {fixed (eq. 14), adaptive (eq. 13
/// with the per-push P(r | β̂)), sequential (eq. 13 with the relevance filter's
/// posterior, RelevanceFilter)} × relevance {relevant, irrelevant}, over the paper's four tasks.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <phri/experiment/experiment_setup.hpp>
#include <phri/experiment/participant.hpp>
#include <phri/inference/relevance_filter.hpp>
#include <phri/inference/theta_update.hpp>

namespace phri {

/// One of the paper's tasks: what the robot knows and which of human_sim.yaml's people
/// corrects it.
struct StudyTask {
  int number = 1;
  std::string known;    ///< the robot's one learnable feature
  std::string preset;     ///< human_sim.yaml preset: θ* and acceptable cost of the person
  std::string corrected;  ///< the feature the person corrects
  /// The person corrects the feature the robot knows.
  bool relevant() const { return corrected == known; }
};

/// Tasks 1–4: 1 knows table, corrects table; 2 knows cup, corrects table; 3 knows cup,
/// corrects cup; 4 knows table, corrects cup.
const std::vector<StudyTask>& studyTasks();

struct OnlineOptions {
  int participants = 12;
  int trials = 2;        ///< the paper's two recorded rounds per task and method
  uint64_t seed = 1;
  std::vector<int> tasks = {1, 2, 3, 4};
  /// Any of "fixed", "adaptive", "sequential", "sequential+suggest", "adaptive+corrected",
  /// "sequential+corrected" (see studyMethod()).
  std::vector<std::string> methods = {"fixed", "adaptive", "sequential", "sequential+suggest"};
  ParticipantRanges ranges;
};

/// One run: a participant, a task, a method, a trial, from the task's initial θ̂ to the goal.
struct OnlineRun {
  int participant = 0;
  int task = 0;
  bool relevant = true;
  std::string method;
  int trial = 0;
  int interactions = 0;          ///< pushes estimated
  double interaction_time = 0.0; ///< s the person spent pushing (monitor start to end)
  double path_length = 0.0;      ///< θ̂ path length through weight space
  double theta_final = 0.0;      ///< the learned weight of the known feature
  double regret_features = 0.0;  ///< Σ_i |Φ_i(ξ_θ*) − Φ_i(ξ_actual)| over table and cup
  double regret_corrected = 0.0; ///< the same over the corrected feature only (θ* ≠ 0), as `phri run-report`
  double regret_cost = 0.0;      ///< θ*ᵀΦ(ξ_actual) − θ*ᵀΦ(ξ_θ*)
  double phi_table = 0.0, phi_cup = 0.0;            ///< Φ(ξ_actual)
  double ideal_phi_table = 0.0, ideal_phi_cup = 0.0;///< Φ(ξ_θ*)
  double mean_p_relevant = 0.0;  ///< mean P(r = 1 | β̂) of the run's pushes (0 without pushes)
  /// Mean relevance-filter posterior over the run's converged pushes, and over those from the
  /// second push on (NaN without such pushes). The filter runs for every method.
  double mean_p_sequential = 0.0, mean_p_sequential_later = 0.0;
  /// The misspecification monitor (it runs for every method): the push that first raised the
  /// alarm (1-based, 0 if none), what it suggested then, and the features the robot accepted,
  /// in order and joined by '+' (sequential+suggest only; empty if none).
  int first_alarm_push = 0;
  std::string suggestion;
  std::string accepted;
  bool reached_goal = false;
  int plans = 0, plan_refusals = 0, replan_failures = 0;
  /// The arm latched its emergency stop (the overspeed stop: a push beyond the effort limits).
  bool arm_stopped = false;
  double sim_time = 0.0;
  double wall_time = 0.0;        ///< not in the CSV: it differs between identical runs
  double planning_time = 0.0;    ///< wall s in the planner; likewise
};

/// One θ̂ step of a run (the path through weight space).
struct OnlineThetaStep {
  int participant = 0, task = 0, trial = 0;
  std::string method;
  int step = 0;
  double time = 0.0;   ///< sim s
  double theta = 0.0;  ///< the known feature's weight
  /// Every feature's weight in the hypothesis space then (it grows when a feature is accepted).
  std::map<std::string, double> weights;
};

/// One estimated push of a run: what the learner and the misspecification monitor saw.
struct OnlinePush {
  int participant = 0, task = 0, trial = 0;
  std::string method;
  int push = 0;                ///< 1-based within the run
  double p_relevant = 0.0;     ///< P(r = 1 | β̂) of the known feature (0 unless converged)
  double p_sequential = 0.0;   ///< the relevance filter's posterior after the push (NaN if not updated)
  bool alarm = false;          ///< the monitor's verdict after the push
  std::string suggestion;      ///< empty when the push was not counted
  /// ρ = ‖u*_f‖² / ‖u_H‖² per feature, the known one and every candidate (NaN: not converged).
  std::map<std::string, double> efficiency;
  /// ΔΦ = Φ(ξ_H) − Φ(ξ_R) per feature, the same features: its sign says which way the push
  /// moved each feature (a correction lowers the person's cost).
  std::map<std::string, double> delta_phi;
};

struct OnlineResult {
  std::vector<Participant> participants;
  std::vector<OnlineRun> runs;
  std::vector<OnlineThetaStep> theta_path;
  std::vector<OnlinePush> pushes;
};

/// How a study method learns.
struct StudyMethod {
  LearningMethod learning = LearningMethod::kAdaptive;
  RelevanceMode relevance = RelevanceMode::kPerPush;
  /// The robot accepts the misspecification monitor's suggestion whenever an alarm names one
  /// (MisspecificationMonitor): the named feature joins θ̂, learned from the task's pushes.
  bool accept_suggestions = false;
  /// The robot knows the corrected feature from the start besides its own, θ̂ at 0 as an
  /// accepted feature's: what accepting the right suggestion at once, before the first push,
  /// would give. A reference for sequential+suggest, not a method a robot could run.
  bool knows_corrected = false;
};
/// fixed, adaptive (per push), sequential, sequential+suggest (sequential, accepting the
/// monitor's suggestions), or adaptive+corrected and sequential+corrected (adaptive and
/// sequential, knowing the corrected feature from the start); throws InputError naming `where`
/// otherwise.
StudyMethod studyMethod(const std::string& name, const std::string& where);

/// Runs participants × tasks × methods × trials, each a ClosedLoop from the task's initial θ̂
/// (theta_learner.yaml's) to the goal. ξ_θ* is planned once per θ* with the person's weights on
/// the true features (efficiency 1 as in planner.yaml). The person's noise seed is shared by the
/// two methods of one participant, task and trial (a paired comparison).
/// `progress(done, total)` after every run. Throws InputError for an unknown task number or
/// when ξ_θ* cannot be planned.
OnlineResult runOnlineExperiment(const ExperimentSetup& setup, const OnlineOptions& options,
                                 const std::function<void(int, int)>& progress = {});

}  // namespace phri
