// phri experiment offline: simulated people correct one feature once per trial; β̂ for every
// hypothesis space; χ² fits of P(β̂ | r); CSVs, relevance.yaml, summary.json, plots, report.md.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include <phri/experiment/offline_experiment.hpp>
#include <phri/inference/roc.hpp>
#include "experiment_support.hpp"
#include "report_writer.hpp"

namespace phri::cli {
namespace {

void writeCsvs(const OfflineResult& r, const std::string& dir) {
  writeParticipantsCsv(r.participants, dir);
  std::ofstream trials(dir + "/trials.csv");
  trials.precision(17);
  trials << "participant,trial,corrected,judge_from,detected,push_time,push_duration,u_h_norm2,peak_force,pushes\n";
  for (const auto& t : r.trials) {
    trials << t.participant << "," << t.trial << "," << t.corrected << "," << t.judge_from << "," << t.detected << ","
           << t.push_time << "," << t.push_duration << "," << t.u_h_norm2 << "," << t.peak_force << "," << t.pushes << "\n";
  }
  std::ofstream samples(dir + "/samples.csv");
  samples.precision(17);
  samples << "participant,trial,push,corrected,known,known_count,feature,relevant,delta_phi,u_h_norm2,u_star_norm2,beta,"
             "p_relevant,status\n";
  for (const auto& s : r.samples) {
    const bool usable = s.status == toString(CorrectionStatus::kConverged);
    const double p = usable ? r.model.probabilityRelevant(s.feature, s.beta) : 0.0;
    samples << s.participant << "," << s.trial << "," << s.push << "," << s.corrected << "," << s.known << "," << s.known_count << ","
            << s.feature << "," << s.relevant << "," << s.delta_phi << "," << s.u_h_norm2 << "," << s.u_star_norm2 << ","
            << s.beta << "," << p << "," << s.status << "\n";
  }
  writeEfficiencies(r.efficiencies, dir + "/efficiencies.csv");
}

/// ROC AUC of β̂ and of P(r = 1 | β̂) (the fitted model, in sample) per feature and overall.
nlohmann::json aucs(const OfflineResult& r) {
  nlohmann::json out = nlohmann::json::object();
  std::vector<std::string> features;
  for (const auto& [f, _] : r.model.features) features.push_back(f);
  features.push_back("all");
  for (const auto& feature : features) {
    std::vector<double> beta, posterior;
    std::vector<bool> labels;
    for (const auto& s : r.samples) {
      if ((feature != "all" && s.feature != feature) || s.status != toString(CorrectionStatus::kConverged)) continue;
      beta.push_back(s.beta);
      posterior.push_back(r.model.probabilityRelevant(s.feature, s.beta));
      labels.push_back(s.relevant);
    }
    const auto number = [](double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); };
    out[feature] = {{"beta", number(rocAuc(beta, labels))}, {"p_relevant", number(rocAuc(posterior, labels))},
                    {"samples", labels.size()}};
  }
  return out;
}

}  // namespace

void addOfflineExperiment(CLI::App& experiment) {
  auto* cmd = experiment.add_subcommand("offline", "simulated people correct table height, distance from them or cup "
                                                   "orientation once per trial; β̂ for every feature subset; χ² fits");
  auto o = std::make_shared<ExperimentOptions>();
  addExperimentOptions(*cmd, *o, 3);
  auto compare = std::make_shared<std::pair<std::string, std::string>>("", "all");
  cmd->add_option("--compare-with", compare->first, "recorded real pushes JSON: compare the simulated people with them "
                                                    "(DIR/people: comparison.md, .csv, .png)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--compare-participants", compare->second, "real participants to compare with: all, even, odd or ids");
  cmd->callback([o, compare] {
    const auto wall_start = std::chrono::steady_clock::now();
    ExperimentSetup setup = loadExperimentSetup(experimentConfigDir(*o), experimentTask(*o), "");
    applyPersonOptions(*o, setup);
    OfflineOptions options;
    options.participants = o->participants;
    options.trials = o->trials;
    options.seed = o->seed;
    std::filesystem::create_directories(o->out);
    const int conditions = static_cast<int>(offlineConditions(options, setup.calibratedPopulation() != nullptr).size());
    ProgressBar bar("offline: trials", options.participants * conditions * options.trials);
    const OfflineResult result = runOfflineExperiment(setup, options, [&](int done, int) { bar.update(done); });
    bar.finish();
    writeCsvs(result, o->out);
    const std::string variant = toString(setup.inference.estimator.variant);
    result.model.save(o->out + "/relevance.yaml",
                      "P(β̂ | r) per feature: maximum-likelihood χ²(df, loc = 0, scale) fits, β̂ variant `" + variant +
                          "` (inference.yaml's beta.variant).\nSource: simulated people, made with\n  phri experiment offline --participants " +
                          std::to_string(o->participants) + " --trials " + std::to_string(o->trials) + " --seed " +
                          std::to_string(o->seed) + " --out DIR\non the task " + std::filesystem::path(setup.task_path).filename().string() +
                          " (docs/results.md, \"Offline β̂ experiment\"). Features not in the\nexperiment use the table's fits (default).");
    nlohmann::json fits = nlohmann::json::array();
    for (const auto& f : result.fits) {
      fits.push_back({{"feature", f.feature}, {"relevant", f.relevant}, {"df", f.fit.distribution.df},
                      {"scale", f.fit.distribution.scale}, {"ks", f.fit.ks_statistic}, {"samples", f.fit.samples}});
    }
    int detected = 0;
    for (const auto& t : result.trials) detected += t.detected;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    const nlohmann::json summary = {
        {"experiment", "offline"},
        {"participants", o->participants},
        {"trials", o->trials},
        {"seed", o->seed},
        {"task", setup.task_path},
        {"variant", variant},
        {"features", options.features},
        {"person_model", toString(setup.human.style)},
        {"trials_run", result.trials.size()},
        {"trials_detected", detected},
        {"samples", result.samples.size()},
        {"fits", fits},
        {"auc", aucs(result)},
        {"wall_time_s", wall},
    };
    nlohmann::json full = summary;
    if (!compare->first.empty()) {
      full["people_comparison"] = writePeopleComparison(result, setup, compare->first,
                                                        participantFilter(compare->second, "--compare-participants"),
                                                        o->out + "/people", "Simulated vs real people (participants " +
                                                                                compare->second + ")");
      if (!o->no_report) runReportScript("people_report.py", "'" + o->out + "/people'");
    }
    std::ofstream(o->out + "/summary.json") << full.dump(2) << "\n";
    if (!o->no_report) runExperimentReport("offline", o->out);
    std::cout << summary.dump(2) << "\n";
  });
}

}  // namespace phri::cli
