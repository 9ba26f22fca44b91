#include <phri/experiment/online_experiment.hpp>

#include <cmath>
#include <map>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <phri/evaluation/run_summary.hpp>
#include <phri/experiment/closed_loop.hpp>
#include <phri/experiment/metrics.hpp>
#include <phri/planning/planner.hpp>
#include <phri/util/error.hpp>

namespace phri {
namespace {

/// Φ(ξ_θ*): the planner with the person's true weights over the task's features.
Eigen::VectorXd idealFeatures(const ExperimentSetup& setup, const Eigen::VectorXd& theta_star) {
  Planner planner(setup.task, setup.planner.planner);
  PlanRequest request = planner.defaultRequest();
  request.theta = theta_star;
  const PlanResult result = planner.plan(request);
  if (!result.usable) throw InputError("online experiment", "no usable plan for θ* (" + result.message + ")");
  return result.features;
}

}  // namespace

const std::vector<StudyTask>& studyTasks() {
  static const std::vector<StudyTask> tasks = {
      {1, "table", "table_relevant", "table"},
      {2, "cup", "table_irrelevant", "table"},
      {3, "cup", "cup_relevant", "cup"},
      {4, "table", "cup_irrelevant", "cup"},
  };
  return tasks;
}

StudyMethod studyMethod(const std::string& name, const std::string& where) {
  if (name == "fixed") return {LearningMethod::kFixed, RelevanceMode::kPerPush, false};
  if (name == "adaptive") return {LearningMethod::kAdaptive, RelevanceMode::kPerPush, false};
  if (name == "sequential") return {LearningMethod::kAdaptive, RelevanceMode::kSequential, false};
  if (name == "sequential+suggest") return {LearningMethod::kAdaptive, RelevanceMode::kSequential, true};
  if (name == "adaptive+corrected") return {LearningMethod::kAdaptive, RelevanceMode::kPerPush, false, true};
  if (name == "sequential+corrected") return {LearningMethod::kAdaptive, RelevanceMode::kSequential, false, true};
  throw InputError(where, "unknown method '" + name +
                              "' (fixed, adaptive, sequential, sequential+suggest, adaptive+corrected, sequential+corrected)");
}

OnlineResult runOnlineExperiment(const ExperimentSetup& setup, const OnlineOptions& options,
                                 const std::function<void(int, int)>& progress) {
  if (options.participants < 1 || options.trials < 1 || options.tasks.empty() || options.methods.empty()) {
    throw InputError("online experiment", "needs at least one participant, trial, task and method");
  }
  for (const auto& name : options.methods) studyMethod(name, "--methods");
  std::vector<StudyTask> tasks;
  for (int number : options.tasks) {
    if (number < 1 || number > 4) throw InputError("--tasks", "task " + std::to_string(number) + " is not one of 1, 2, 3, 4");
    tasks.push_back(studyTasks()[static_cast<size_t>(number - 1)]);
  }
  const int table = setup.featureIndex("table", "online experiment"), cup = setup.featureIndex("cup", "online experiment");
  std::vector<bool> counted(setup.task.features.size(), false);
  counted[static_cast<size_t>(table)] = counted[static_cast<size_t>(cup)] = true;

  std::map<std::string, HumanSimServiceConfig> people;
  std::map<std::string, std::pair<Eigen::VectorXd, Eigen::VectorXd>> ideal;  // preset → (θ*, Φ(ξ_θ*))
  for (const auto& task : tasks) {
    if (people.count(task.preset)) continue;
    people.emplace(task.preset, setup.preset(task.preset));
    // The preset gives the objective; how the person pushes is the experiment's person.
    SimulatedHumanConfig& person = people.at(task.preset).human;
    const auto objective = person.theta_star;
    const double acceptable = person.acceptable_cost;
    person = setup.human;
    person.theta_star = objective;
    person.acceptable_cost = acceptable;
    Eigen::VectorXd theta_star = setup.planner.theta;  // efficiency as the planner weighs it
    for (const auto& [name, weight] : people.at(task.preset).human.theta_star) {
      theta_star[setup.featureIndex(name, setup.human_config_path + ": " + task.preset)] = weight;
    }
    ideal[task.preset] = {theta_star, idealFeatures(setup, theta_star)};
  }

  OnlineResult result;
  result.participants = makeParticipants(options.participants, options.seed, options.ranges, setup.calibratedPopulation());
  const int total = options.participants * static_cast<int>(tasks.size()) * static_cast<int>(options.methods.size()) *
                    options.trials;
  int done = 0;
  for (const Participant& person : result.participants) {
    for (const auto& task : tasks) {
      for (const std::string& method_name : options.methods) {
        const StudyMethod method = studyMethod(method_name, "--methods");
        for (int trial = 1; trial <= options.trials; ++trial) {
          const uint64_t trial_seed = mixSeed(person.seed, 100 + static_cast<uint64_t>(task.number), static_cast<uint64_t>(trial));
          ClosedLoopConfig loop;
          loop.estimators = {{task.known}};
          if (method.knows_corrected && !task.relevant()) loop.estimators.front().push_back(task.corrected);
          loop.learn = true;
          loop.method = method.learning;
          loop.relevance_mode = method.relevance;
          loop.suggest = true;
          loop.accept_suggestions = method.accept_suggestions;
          loop.human = person.apply(people.at(task.preset).human, trial_seed);
          loop.sensor_seed = mixSeed(trial_seed, 1);
          loop.max_sim_time = setup.planner.start_delay + setup.task.duration + 20.0;
          ClosedLoop system(setup, loop);
          const LoopRecord record = system.run();

          FeatureSet features = setup.task.featureSet();
          const Eigen::VectorXd phi = features.evaluate(record.executed.waypoints);
          const auto& [theta_star, phi_ideal] = ideal.at(task.preset);
          const StudyRegret r = studyRegret(theta_star, phi_ideal, phi, counted);
          OnlineRun run;
          run.participant = person.id;
          run.task = task.number;
          run.relevant = task.relevant();
          run.method = method_name;
          run.trial = trial;
          run.interactions = static_cast<int>(record.pushes.size());
          double p_sum = 0.0;
          for (const auto& push : record.pushes) {
            run.interaction_time += push.duration;
            for (const auto& f : push.reports.front().estimate.features) p_sum += f.p_relevant;
          }
          run.mean_p_relevant = record.pushes.empty() ? 0.0 : p_sum / static_cast<double>(record.pushes.size());
          double s_all = 0.0, s_later = 0.0;
          int n_all = 0, n_later = 0;
          for (const auto& push : record.pushes) {
            if (push.p_sequential.size() == 0 || std::isnan(push.p_sequential[0])) continue;
            s_all += push.p_sequential[0];
            if (n_all++ > 0) {
              s_later += push.p_sequential[0];
              ++n_later;
            }
          }
          run.mean_p_sequential = n_all ? s_all / n_all : std::nan("");
          run.mean_p_sequential_later = n_later ? s_later / n_later : std::nan("");
          for (size_t k = 0; k < record.pushes.size(); ++k) {
            const auto& verdict = record.pushes[k].verdict;
            if (verdict && verdict->alarm && run.first_alarm_push == 0) {
              run.first_alarm_push = static_cast<int>(k) + 1;
              run.suggestion = verdict->suggestion;
            }
          }
          run.accepted = fmt::format("{}", fmt::join(record.accepted_features, "+"));
          for (size_t k = 0; k < record.pushes.size(); ++k) {
            const LoopPush& push = record.pushes[k];
            const PushEstimate& estimate = push.reports.front().estimate;
            OnlinePush row;
            row.participant = person.id;
            row.task = task.number;
            row.trial = trial;
            row.method = method_name;
            row.push = static_cast<int>(k) + 1;
            if (!estimate.features.empty()) row.p_relevant = estimate.features.front().p_relevant;
            row.p_sequential = push.p_sequential.size() ? push.p_sequential[0] : std::nan("");
            if (push.verdict) {
              row.alarm = push.verdict->alarm;
              row.suggestion = push.verdict->suggestion;
            }
            for (const auto* group : {&estimate.features, &estimate.candidates}) {
              for (const FeatureEstimate& f : *group) {
                row.efficiency[f.name] = pushEfficiency(f, estimate.u_h_norm2).value_or(std::nan(""));
                row.delta_phi[f.name] = f.delta_phi;
              }
            }
            result.pushes.push_back(row);
          }
          // The path through the weights of the features known from the start.
          std::vector<ThetaState> thetas = record.thetas;
          for (auto& t : thetas) t.theta.conservativeResize(static_cast<Eigen::Index>(1));
          run.path_length = thetaPathLength(thetaVectors(thetas));
          run.theta_final = record.thetas.back().theta[0];
          run.regret_features = r.features;
          run.regret_corrected = regret(people.at(task.preset).human.theta_star, features.names(), phi, phi_ideal).feature_total;
          run.regret_cost = r.cost;
          run.phi_table = phi[table];
          run.phi_cup = phi[cup];
          run.ideal_phi_table = phi_ideal[table];
          run.ideal_phi_cup = phi_ideal[cup];
          run.reached_goal = record.reached_goal;
          run.plans = record.plans;
          run.plan_refusals = record.plan_refusals;
          run.replan_failures = record.replan_failures;
          run.arm_stopped = record.arm_stopped;
          run.sim_time = record.sim_time;
          run.wall_time = record.wall_time;
          run.planning_time = record.planning_time;
          result.runs.push_back(run);
          for (size_t k = 0; k < record.thetas.size(); ++k) {
            const ThetaState& state = record.thetas[k];
            OnlineThetaStep step{person.id, task.number, trial, run.method, static_cast<int>(k),
                                 1e-6 * static_cast<double>(state.utime), state.theta[0], {}};
            for (size_t i = 0; i < state.features.size(); ++i) step.weights[state.features[i]] = state.theta[static_cast<Eigen::Index>(i)];
            result.theta_path.push_back(std::move(step));
          }
          if (progress) progress(++done, total);
        }
      }
    }
  }
  return result;
}

}  // namespace phri
