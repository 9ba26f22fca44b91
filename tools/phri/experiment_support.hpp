#pragma once
// Shared by the `phri experiment` sub-commands: options, the progress bar, CSV helpers.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>

#include <phri/experiment/experiment_setup.hpp>
#include <phri/experiment/offline_experiment.hpp>
#include <phri/experiment/participant.hpp>
#include <phri/inference/relevance_fit.hpp>

namespace phri::cli {

/// Options common to both experiments.
struct ExperimentOptions {
  int participants = 12;
  int trials = 3;
  uint64_t seed = 1;
  std::string out, task, config_dir, relevance;
  bool no_report = false;  ///< CSVs and summary.json only (no plots, no report.md)
  std::string person_model;  ///< "wrench" or "calibrated"; empty: human_sim.yaml's
  std::string people;        ///< a people file in place of human_sim.yaml's
};

/// Adds --participants, --trials, --seed, --out, --task and --config to `cmd`.
void addExperimentOptions(CLI::App& cmd, ExperimentOptions& o, int default_trials);
/// The task and config paths, defaulting to the shipped study task and deploy/config.
std::string experimentTask(const ExperimentOptions& o);
std::string experimentConfigDir(const ExperimentOptions& o);

/// Applies --person-model and --people to the loaded setup's person.
void applyPersonOptions(const ExperimentOptions& o, ExperimentSetup& setup);

/// Which recorded participants a calibration or comparison uses: "all", "even", "odd" or a
/// comma-separated list of ids. Throws InputError naming `option` otherwise.
std::function<bool(int)> participantFilter(const std::string& text, const std::string& option);

/// Compares `result`'s simulated people with the real pushes of `data_path` (the participants
/// `filter` selects) into `dir` (comparison.csv/.md, distributions.csv, comparison plots);
/// returns the rows as JSON.
nlohmann::json writePeopleComparison(const OfflineResult& result, const ExperimentSetup& setup,
                                     const std::string& data_path, const std::function<bool(int)>& filter,
                                     const std::string& dir, const std::string& title);

/// A one-line progress bar with elapsed time and ETA on stderr, redrawn in place.
class ProgressBar {
 public:
  ProgressBar(std::string what, int total);
  void update(int done);
  void finish();

 private:
  std::string what_;
  int total_;
  std::chrono::steady_clock::time_point start_;
};

/// DIR/participants.csv: one row per simulated participant and their traits.
void writeParticipantsCsv(const std::vector<Participant>& participants, const std::string& dir);

/// `path` (efficiencies.csv): push,feature,corrected,rho per row, the input of
/// fit-relevance --efficiencies.
void writeEfficiencies(const std::vector<EfficiencySample>& samples, const std::string& path);

/// Runs tools/report/experiment_report.py for DIR (offline|online); throws std::runtime_error
/// when it fails, since report.md is one of the experiment's outputs.
void runExperimentReport(const std::string& kind, const std::string& dir);

}  // namespace phri::cli

namespace phri::cli {
/// `phri experiment offline` and `phri experiment online`, added under `experiment`.
void addOfflineExperiment(CLI::App& experiment);
void addOnlineExperiment(CLI::App& experiment);
}  // namespace phri::cli
