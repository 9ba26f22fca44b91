// phri calibrate-people: fits the simulated people's population to recorded real pushes; and
// the comparison of simulated with real people that it and `phri experiment offline` write.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

#include <phri/config/people_file.hpp>
#include <phri/experiment/people_calibration.hpp>
#include <phri/experiment/people_comparison.hpp>
#include <phri/experiment/recorded_scoring.hpp>
#include <phri/util/data_paths.hpp>
#include <phri/util/error.hpp>
#include <phri/util/log_odds.hpp>
#include "commands.hpp"
#include "experiment_support.hpp"
#include "report_writer.hpp"

namespace phri::cli {
namespace {

// The source tree's commit, so a people file says what code fitted it ("unknown" outside git).
std::string sourceCommit() {
  const std::string command = std::string("git -C '") + PHRI_SOURCE_DIR + "' describe --always --dirty 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return "unknown";
  char line[128] = {0};
  if (!std::fgets(line, sizeof line, pipe.get())) return "unknown";
  std::string text(line);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text.empty() ? "unknown" : text;
}

nlohmann::json populationSummary(const PersonPopulation& p, const CalibrationData& data) {
  nlohmann::json efficiency = nlohmann::json::object(), magnitude = nlohmann::json::object();
  for (const auto& [f, m] : p.efficiency.mean) efficiency[f] = logistic(m);  // the median of a logit-normal
  for (const auto& [f, m] : p.magnitude.mean) magnitude[f] = std::exp(m);
  return {{"pushes", data.pushes.size()},
          {"records", data.records},
          {"participants", data.participants},
          {"runs", data.runs.size()},
          {"skipped", data.skipped.size()},
          {"median_rho", efficiency},
          {"efficiency_sd", {{"between_person", p.efficiency.between_person_sd}, {"within_person", p.efficiency.within_person_sd}}},
          {"median_u_h_norm", magnitude},
          {"magnitude_sd", {{"between_person", p.magnitude.between_person_sd}, {"within_person", p.magnitude.within_person_sd}}},
          {"first_push_median_s", p.first_push.median()},
          {"gap_median_s", p.gap.median()},
          {"stop_probability", p.stop_probability}};
}

}  // namespace

void applyPersonOptions(const ExperimentOptions& o, ExperimentSetup& setup) {
  SimulatedHumanConfig& h = setup.human;
  if (!o.person_model.empty()) h.style = parsePersonStyle(o.person_model, "--person-model");
  if (!o.people.empty() || (h.style == PersonStyle::kCalibrated && !h.person)) {
    const std::string path = !o.people.empty() ? o.people : dataPath("config/people.yaml");
    const PersonPopulation population = loadPeople(path);
    h.person = PersonModel(population, PersonTraits{});  // each participant brings their own traits
  }
}

std::function<bool(int)> participantFilter(const std::string& text, const std::string& option) {
  if (text.empty() || text == "all") return {};
  if (text == "even") return [](int id) { return id % 2 == 0; };
  if (text == "odd") return [](int id) { return id % 2 != 0; };
  std::set<int> ids;
  std::stringstream list(text);
  for (std::string item; std::getline(list, item, ',');) {
    try {
      size_t used = 0;
      ids.insert(std::stoi(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError(option, "'" + text + "' is not all, even, odd or a list of participant ids");
    }
  }
  return [ids](int id) { return ids.count(id) > 0; };
}

nlohmann::json writePeopleComparison(const OfflineResult& result, const ExperimentSetup& setup, const std::string& data_path,
                                     const std::function<bool(int)>& filter, const std::string& dir, const std::string& title) {
  const Task& task = setup.task;
  RecordedPushFile data = readRecordedPushes(data_path, task.robot->dof(), task.deformation_window, task.deformation_mu);
  if (filter) {
    std::vector<RecordedPush> kept;
    for (auto& p : data.pushes) {
      if (filter(p.participant)) kept.push_back(std::move(p));
    }
    data.pushes = std::move(kept);
  }
  if (data.pushes.empty()) throw InputError(data_path, "no recorded pushes of the selected participants");
  const std::vector<ScoredFeature> scored = scoreRecordedPushes(data, task, setup.inference);
  std::vector<ComparedValue> values = realValues(scored, observeRuns(data));
  const std::vector<ComparedValue> simulated = simulatedValues(result);
  values.insert(values.end(), simulated.begin(), simulated.end());
  const std::vector<ComparisonRow> rows = compareValues(values);
  std::filesystem::create_directories(dir);
  writeComparison(values, rows, dir, title);
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : rows) {
    out.push_back({{"quantity", r.quantity}, {"feature", r.feature}, {"relevance", r.relevance}, {"real_n", r.real_samples},
                   {"sim_n", r.simulated_samples}, {"real_median", r.real_median}, {"sim_median", r.simulated_median},
                   {"ks", r.ks}, {"p", r.p_value}});
  }
  return out;
}

void addCalibratePeopleCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("calibrate-people", "fit the simulated people's population (push efficiency, ignored "
                                                     "direction, size, timing) to recorded real pushes");
  struct Options {
    std::string data, out, task, fit_participants = "all", report, thresholds;
    int participants = 12, trials = 3;
    uint64_t seed = 1;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--data", o->data, "recorded pushes JSON (the authors' pilot schema)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "people file to write (e.g. deploy/config/people.yaml)")->required();
  cmd->add_option("--task", o->task, "task whose features and deformation (μ: the data's torque sign) measure the "
                                     "pushes (default: deploy/tasks/study.yaml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--thresholds", o->thresholds, "N·m per joint the recordings' pushes were detected above "
                                                 "(default: the authors' 4,5,3,4,1.5,1.5,1.5)");
  cmd->add_option("--fit-participants", o->fit_participants, "fit on: all, even, odd or a list of ids (default all)");
  cmd->add_option("--report", o->report, "also run the offline experiment with the fitted people and compare them with "
                                         "the real ones into this directory (fitted and, for a split, held-out people)");
  cmd->add_option("--participants", o->participants, "simulated participants of the --report experiment")->check(CLI::Range(1, 1000));
  cmd->add_option("--trials", o->trials, "trials per condition of the --report experiment")->check(CLI::Range(1, 100));
  cmd->add_option("--seed", o->seed, "seed of the --report experiment");
  cmd->callback([o] {
    const std::string task_path = o->task.empty() ? dataPath("tasks/study.yaml") : o->task;
    const Task task = loadTask(task_path);
    const RecordedPushFile data = readRecordedPushes(o->data, task.robot->dof(), task.deformation_window, task.deformation_mu);
    const auto fit_filter = participantFilter(o->fit_participants, "--fit-participants");
    CalibrationOptions options;
    if (!o->thresholds.empty()) options.detection_thresholds = parseNumberList(o->thresholds, "--thresholds");
    if (options.detection_thresholds.size() != task.robot->dof()) {
      throw InputError("--thresholds", "needs one threshold per joint (" + std::to_string(task.robot->dof()) + ")");
    }
    const CalibrationData observed = observePushes(data, task, fit_filter, options.detection_thresholds);
    PersonPopulation population = fitPopulation(observed, options);
    const std::string commit = sourceCommit();
    population.source = std::filesystem::path(o->data).filename().string() + ", participants " + o->fit_participants + ", " +
                        std::to_string(observed.pushes.size()) + " distinct pushes of " + std::to_string(observed.participants) +
                        " people, commit " + commit;
    savePeople(o->out, population,
               "Simulated people's population, fitted to real recorded pushes by\n  phri calibrate-people --data " +
                   std::filesystem::path(o->data).filename().string() + " --fit-participants " + o->fit_participants +
                   " --task " + std::filesystem::path(task_path).filename().string() + " --out " +
                   std::filesystem::path(o->out).filename().string() + "\nat commit " + commit + " from " +
                   std::to_string(observed.records) + " records (" + std::to_string(observed.pushes.size()) +
                   " distinct pushes, " + std::to_string(observed.participants) + " people, " +
                   std::to_string(observed.runs.size()) +
                   " one-feature runs). Estimators: common/experiment/people_calibration.hpp;\nmeaning of every number: "
                   "common/sim/person_model.hpp and docs/results.md (\"Calibrated people\").");
    nlohmann::json summary = {{"people", o->out}, {"fit", populationSummary(population, observed)}};
    if (!o->report.empty()) {
      ExperimentSetup setup = loadExperimentSetup(dataPath("config"), task_path, "");
      setup.human.style = PersonStyle::kCalibrated;
      setup.human.person = PersonModel(population, PersonTraits{});
      OfflineOptions options;
      options.participants = o->participants;
      options.trials = o->trials;
      options.seed = o->seed;
      const int conditions = static_cast<int>(offlineConditions(options, true).size());
      ProgressBar bar("calibrate-people: offline trials", options.participants * conditions * options.trials);
      const OfflineResult result = runOfflineExperiment(setup, options, [&](int done, int) { bar.update(done); });
      bar.finish();
      summary["in_sample"] = writePeopleComparison(result, setup, o->data, fit_filter, o->report + "/fitted",
                                                   "Simulated vs real people: the participants fitted on (" + o->fit_participants + ")");
      if (fit_filter) {
        const auto held_out = [fit_filter](int id) { return !fit_filter(id); };
        summary["held_out"] = writePeopleComparison(result, setup, o->data, held_out, o->report + "/held_out",
                                                    "Simulated vs real people: the participants not fitted on");
      }
      if (!runReportScript("people_report.py", "'" + o->report + "'")) {
        throw std::runtime_error("tools/report/people_report.py failed for " + o->report);
      }
    }
    std::cout << summary.dump(2) << "\n";
  });
}

}  // namespace phri::cli
