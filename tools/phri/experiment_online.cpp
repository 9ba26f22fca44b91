// phri experiment online: the paper's 2 × 2 within-subjects study with simulated people;
// runs.csv, theta_path.csv, pushes.csv, participants.csv, summary.json, plots and report.md.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <nlohmann/json.hpp>

#include <phri/experiment/online_experiment.hpp>
#include <phri/util/data_paths.hpp>
#include <phri/util/error.hpp>
#include "commands.hpp"
#include "experiment_support.hpp"

namespace phri::cli {
namespace {

/// One cell per name, in the names' order: the value, or empty where `values` has none.
void writeNamedCells(std::ostream& out, const std::set<std::string>& names, const std::map<std::string, double>& values) {
  for (const auto& name : names) {
    const auto it = values.find(name);
    out << ",";
    if (it != values.end()) out << it->second;
  }
}

void writeCsvs(const OnlineResult& r, const std::string& dir) {
  writeParticipantsCsv(r.participants, dir);
  std::ofstream runs(dir + "/runs.csv");
  runs.precision(17);
  runs << "participant,task,relevant,method,trial,interactions,interaction_time,path_length,theta_final,regret_features,"
          "regret_corrected,regret_cost,phi_table,phi_cup,ideal_phi_table,ideal_phi_cup,mean_p_relevant,reached_goal,plans,plan_refusals,"
          "replan_failures,sim_time,mean_p_sequential,mean_p_sequential_later,first_alarm_push,suggestion,accepted,arm_stopped\n";
  for (const auto& x : r.runs) {
    runs << x.participant << "," << x.task << "," << x.relevant << "," << x.method << "," << x.trial << "," << x.interactions
         << "," << x.interaction_time << "," << x.path_length << "," << x.theta_final << "," << x.regret_features << ","
         << x.regret_corrected << "," << x.regret_cost << "," << x.phi_table << "," << x.phi_cup << "," << x.ideal_phi_table << "," << x.ideal_phi_cup
         << "," << x.mean_p_relevant << "," << x.reached_goal << "," << x.plans << "," << x.plan_refusals << ","
         << x.replan_failures << "," << x.sim_time << "," << x.mean_p_sequential << "," << x.mean_p_sequential_later << ","
         << x.first_alarm_push << "," << (x.suggestion.empty() ? "none" : x.suggestion) << ","
         << (x.accepted.empty() ? "none" : x.accepted) << "," << x.arm_stopped << "\n";
  }
  std::ofstream path(dir + "/theta_path.csv");
  path.precision(17);
  std::set<std::string> learned;
  for (const auto& s : r.theta_path) {
    for (const auto& [name, _] : s.weights) learned.insert(name);
  }
  path << "participant,task,method,trial,step,time,theta";
  for (const auto& name : learned) path << ",theta_" << name;  // empty: not in the hypothesis space then
  path << "\n";
  for (const auto& s : r.theta_path) {
    path << s.participant << "," << s.task << "," << s.method << "," << s.trial << "," << s.step << "," << s.time << "," << s.theta;
    writeNamedCells(path, learned, s.weights);
    path << "\n";
  }
  std::ofstream pushes(dir + "/pushes.csv");
  pushes.precision(17);
  std::set<std::string> features;
  for (const auto& p : r.pushes) {
    for (const auto& [name, _] : p.efficiency) features.insert(name);
  }
  pushes << "participant,task,method,trial,push,p_relevant,p_sequential,alarm,suggestion";
  for (const auto& name : features) pushes << ",rho_" << name;
  for (const auto& name : features) pushes << ",dphi_" << name;
  pushes << "\n";
  for (const auto& p : r.pushes) {
    pushes << p.participant << "," << p.task << "," << p.method << "," << p.trial << "," << p.push << "," << p.p_relevant << ","
           << p.p_sequential << "," << p.alarm << "," << (p.suggestion.empty() ? "none" : p.suggestion);
    writeNamedCells(pushes, features, p.efficiency);
    writeNamedCells(pushes, features, p.delta_phi);
    pushes << "\n";
  }
}

}  // namespace

void addOnlineExperiment(CLI::App& experiment) {
  auto* cmd = experiment.add_subcommand("online", "the online study (method fixed|adaptive|sequential|sequential+suggest x relevance) "
                                                  "over the paper's four tasks, with simulated people");
  auto o = std::make_shared<ExperimentOptions>();
  addExperimentOptions(*cmd, *o, 2);
  auto tasks = std::make_shared<std::string>("1,2,3,4");
  auto methods = std::make_shared<std::string>("fixed,adaptive,sequential,sequential+suggest");
  cmd->add_option("--relevance", o->relevance, "relevance model YAML (default: deploy/config/relevance_sim.yaml, "
                                               "fitted by `phri experiment offline`)")->check(CLI::ExistingFile);
  cmd->add_option("--tasks", *tasks, "the paper's tasks to run, e.g. 1,2 (default 1,2,3,4)");
  cmd->add_option("--methods", *methods, "learning methods to compare: fixed (eq. 14), adaptive (eq. 13, "
                                         "per-push relevance), sequential (the relevance filter), sequential+suggest (sequential, "
                                         "accepting the misspecification monitor's suggestion); references: adaptive+corrected, "
                                         "sequential+corrected (knowing the corrected feature from the start) (default: the first four)");
  cmd->callback([o, tasks, methods] {
    const auto wall_start = std::chrono::steady_clock::now();
    OnlineOptions options;
    options.participants = o->participants;
    options.trials = o->trials;
    options.seed = o->seed;
    options.tasks.clear();
    for (double t : parseNumberList(*tasks, "--tasks")) {
      if (t != static_cast<int>(t)) throw InputError("--tasks", "task numbers are integers 1 to 4");
      options.tasks.push_back(static_cast<int>(t));
    }
    options.methods = parseNameList(*methods);
    for (const auto& m : options.methods) studyMethod(m, "--methods");
    const std::string relevance = o->relevance.empty() ? dataPath("config/relevance_sim.yaml") : o->relevance;
    ExperimentSetup setup = loadExperimentSetup(experimentConfigDir(*o), experimentTask(*o), relevance);
    applyPersonOptions(*o, setup);
    std::filesystem::create_directories(o->out);
    ProgressBar bar("online: runs", options.participants * static_cast<int>(options.tasks.size()) *
                                        static_cast<int>(options.methods.size()) * options.trials);
    const OnlineResult result = runOnlineExperiment(setup, options, [&](int done, int) { bar.update(done); });
    bar.finish();
    writeCsvs(result, o->out);
    double planning = 0.0, loops = 0.0;
    for (const auto& r : result.runs) {
      planning += r.planning_time;
      loops += r.wall_time;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    const nlohmann::json summary = {
        {"experiment", "online"},
        {"participants", o->participants},
        {"trials", o->trials},
        {"seed", o->seed},
        {"person_model", toString(setup.human.style)},
        {"tasks", options.tasks},
        {"methods", options.methods},
        {"switch_probability", setup.inference.learner.relevance.switch_probability},
        {"relevance_prior", setup.inference.learner.relevance.prior},
        {"task", setup.task_path},
        {"relevance", relevance},
        {"variant", toString(setup.inference.estimator.variant)},
        {"runs", result.runs.size()},
        {"wall_time_s", wall},
        {"loop_wall_time_s", loops},
        {"planning_wall_time_s", planning},
    };
    std::ofstream(o->out + "/summary.json") << summary.dump(2) << "\n";
    if (!o->no_report) runExperimentReport("online", o->out);
    std::cout << summary.dump(2) << "\n";
  });
}

}  // namespace phri::cli
