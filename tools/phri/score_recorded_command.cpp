// phri score-recorded: the production β-estimator on recorded real pushes, beside the
// authors' own logged ΔΦ and β̂.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include <phri/experiment/recorded_scoring.hpp>
#include <phri/formats/trajectory_file.hpp>
#include <phri/inference/roc.hpp>
#include <phri/util/data_paths.hpp>
#include <phri/util/error.hpp>
#include "commands.hpp"
#include "experiment_support.hpp"
#include "report_writer.hpp"

namespace phri::cli {
namespace {


double median(std::vector<double> values) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  return values[static_cast<size_t>(std::lround(q * (values.size() - 1)))];
}

/// In-sample χ² fits of one β̂ variant on these rows (the model `fit-relevance` would make).
RelevanceModel fitInSample(const std::vector<ScoredFeature>& rows, BetaVariant variant) {
  std::map<std::string, std::vector<double>> samples[2];
  for (const auto& row : rows) {
    const double beta = row.beta(variant);
    if (beta > 0.0) samples[row.relevant][row.feature].push_back(beta);
  }
  RelevanceModel model;
  model.variant = variant;
  for (const auto& [feature, relevant] : samples[1]) {
    const auto irrelevant = samples[0].find(feature);
    if (relevant.size() < 2 || irrelevant == samples[0].end() || irrelevant->second.size() < 2) continue;
    model.features[feature] = {fitChiSquared(relevant).distribution, fitChiSquared(irrelevant->second).distribution};
  }
  return model;
}

double posterior(const RelevanceModel& model, const ScoredFeature& row, BetaVariant variant) {
  if (!model.features.count(row.feature)) return std::nan("");
  return model.probabilityRelevant(row.feature, row.beta(variant));
}

void writeSamples(const std::vector<ScoredFeature>& rows, BetaVariant variant, const std::string& path) {
  std::ofstream out(path);
  out.precision(17);
  out << "feature,relevant,beta,k\n";
  for (const auto& row : rows) {
    const double beta = row.beta(variant);
    if (beta > 0.0) out << row.feature << "," << row.relevant << "," << beta << "," << row.known_count << "\n";
  }
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : "+") + n;
  return out;
}

/// suggestions.csv and candidates.csv; returns the summary: alarm and naming rates by class.
nlohmann::json writeSuggestions(const RecordedSuggestions& s, const MisspecificationOptions& options, const std::string& dir) {
  std::ofstream candidates(dir + "/candidates.csv");
  candidates.precision(17);
  candidates << "push,feature,status,rho\n";
  for (const auto& c : s.candidates) candidates << c.push << "," << c.feature << "," << toString(c.status) << "," << c.rho << "\n";
  std::ofstream csv(dir + "/suggestions.csv");
  csv.precision(6);
  csv << "participant,run,known,corrected,pushes_used,alarm,suggested,evidence,first_alarm_push\n";
  // Runs by what the person corrected relative to what the robot knew.
  std::map<std::string, std::map<std::string, int>> confusion;  // corrected (not known) → suggested
  int relevant_runs = 0, false_alarms = 0;
  std::map<std::string, std::array<int, 3>> by_corrected;  // runs, alarms, alarms within 3 pushes
  for (const auto& run : s.runs) {
    std::ostringstream evidence;
    evidence << std::fixed << std::setprecision(3);
    for (const auto& [name, rho] : run.verdict.candidate_evidence) evidence << (evidence.tellp() > 0 ? " " : "") << name << "=" << rho;
    csv << run.participant << "," << run.run << "," << joined(run.known) << "," << run.corrected << "," << run.verdict.evidence_pushes
        << "," << run.verdict.alarm << "," << run.verdict.suggestion << ",\"" << evidence.str() << "\"," << run.first_alarm_push << "\n";
    const bool relevant = std::find(run.known.begin(), run.known.end(), run.corrected) != run.known.end();
    const bool alarmed = run.first_alarm_push > 0;
    if (relevant) {
      ++relevant_runs;
      false_alarms += alarmed;
      continue;
    }
    auto& counts = by_corrected[run.corrected];
    ++counts[0];
    counts[1] += alarmed;
    counts[2] += alarmed && run.first_alarm_push <= 3;
    if (alarmed) ++confusion[run.corrected][run.verdict.suggestion];
  }
  nlohmann::json rates = nlohmann::json::object();
  for (const auto& [corrected, c] : by_corrected) rates[corrected] = {{"runs", c[0]}, {"alarms", c[1]}, {"alarms_within_3", c[2]}};
  return {{"options", {{"alarm_below", options.alarm_below}, {"alarm_below_if_explained", options.alarm_below_if_explained},
                       {"alarm_after", options.alarm_after}, {"unexplained_after", options.unexplained_after},
                       {"evidence_pushes", options.evidence_pushes}, {"explain_min", options.explain_min}}},
          {"relevant_runs", relevant_runs},
          {"false_alarms", false_alarms},
          {"irrelevant", rates},
          {"confusion_alarmed", confusion}};
}

}  // namespace

void addScoreRecordedCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("score-recorded", "re-score recorded human pushes (authors' pilot-data schema) with phri's β-estimator");
  struct Options {
    std::string data, variant = "authors", relevance, out, task, config;
    bool suggest = false;
    bool chance_held_out = false;
    bool held_out = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--data", o->data, "recorded pushes JSON")->required();
  cmd->add_option("--variant", o->variant, "β̂ variant for P(r | β̂): authors or paper");
  cmd->add_option("--relevance", o->relevance, "relevance model YAML (default: the inference config's)");
  cmd->add_option("--out", o->out, "output directory")->required();
  cmd->add_option("--task", o->task, "task YAML (default: the shipped default task)");
  cmd->add_option("--config", o->config, "inference config YAML (default: the shipped one)");
  auto* suggest = cmd->add_flag("--suggest", o->suggest,
                "also run the misspecification monitor over every run: DIR/suggestions.csv, DIR/candidates.csv, and "
                "DIR/efficiencies.csv (every feature's rho per push, for fit-relevance --efficiencies)");
  cmd->add_flag("--chance-held-out", o->chance_held_out,
                "with --suggest: each participant's chance efficiencies fitted on the other participants' pushes "
                "(leave-one-participant-out), instead of the relevance model's")
      ->needs(suggest);
  cmd->add_flag("--held-out", o->held_out,
                "with --suggest: each participant's relevance model (fit-relevance's fits, min 20 samples per K) and "
                "chance efficiencies fitted on the other participants' pushes, for the alarm; implies --chance-held-out")
      ->needs(suggest);
  cmd->callback([o] {
    const Task task = loadTask(o->task.empty() ? dataPath("tasks/default.yaml") : o->task);
    InferenceConfig config = loadInferenceConfig(o->config.empty() ? defaultInferenceConfigPath() : o->config);
    config.estimator.variant = parseBetaVariant(o->variant, "--variant");
    if (!o->relevance.empty()) config.relevance = RelevanceModel::load(o->relevance);
    const RecordedPushFile data = readRecordedPushes(o->data, task.robot->dof(), task.deformation_window, task.deformation_mu);
    for (const auto& reason : data.rejected) std::cerr << "phri: " << o->data << ": skipped " << reason << "\n";
    if (data.pushes.empty()) throw InputError(o->data, "has no valid pushes");
    const std::vector<ScoredFeature> rows = scoreRecordedPushes(data, task, config);

    std::filesystem::create_directories(o->out);
    {
      std::ofstream csv(o->out + "/scores.csv");
      csv.precision(17);
      csv << "push,feature,relevant,delta_phi,authors_delta_phi,u_star_norm2,beta_authors,beta_paper,authors_beta,p_relevant,p_relevant_sequential\n";
      for (const auto& r : rows) {
        csv << r.push << "," << r.feature << "," << r.relevant << "," << r.delta_phi << "," << r.authors_delta_phi << ","
            << r.u_star_norm2 << "," << r.beta_authors << "," << r.beta_paper << "," << r.authors_beta << "," << r.p_relevant << ","
            << r.p_relevant_sequential << "\n";
      }
    }
    writeSamples(rows, BetaVariant::kAuthors, o->out + "/samples_authors.csv");
    writeSamples(rows, BetaVariant::kPaper, o->out + "/samples_paper.csv");

    // Agreement with the authors' logged values.
    double max_dphi_error = 0.0;
    int dphi_over = 0;
    std::map<std::string, int> statuses;
    std::vector<double> ratio;  // their implied ‖u*‖² / ours
    int theirs_smaller = 0;
    for (const auto& r : rows) {
      const double e = std::abs(r.delta_phi - r.authors_delta_phi);
      max_dphi_error = std::max(max_dphi_error, e);
      dphi_over += e > 1e-9;
      ++statuses[toString(r.status)];
      if (r.status == CorrectionStatus::kConverged && r.u_star_norm2 > 0.0 && r.authors_beta > 0.0) {
        ratio.push_back(r.authorsImpliedUStarNorm2() / r.u_star_norm2);
        theirs_smaller += ratio.back() < 1.0;
      }
    }

    // Relevance detection: ROC AUC per feature and over all rows, for each score.
    const RelevanceModel fit_authors = fitInSample(rows, BetaVariant::kAuthors);
    const RelevanceModel fit_paper = fitInSample(rows, BetaVariant::kPaper);
    // What the configured kind of model gives a person it was not fitted on (rescoreHeldOut),
    // when the others' pushes can be fitted (a small file may not hold enough of them).
    std::vector<ScoredFeature> held_out;
    std::string held_out_error;
    try {
      held_out = rescoreHeldOut(rows, config);
    } catch (const InputError& e) {
      if (o->held_out) throw;
      held_out_error = e.what();
    }
    const auto heldOut = [&](const ScoredFeature& r) -> const ScoredFeature& { return held_out[static_cast<size_t>(&r - rows.data())]; };
    const std::vector<std::pair<std::string, std::function<double(const ScoredFeature&)>>> scores = {
        {"beta_authors (ours)", [](const ScoredFeature& r) { return r.beta_authors; }},
        {"beta_paper (ours)", [](const ScoredFeature& r) { return r.beta_paper; }},
        {"authors_beta (theirs, logged)", [](const ScoredFeature& r) { return r.authors_beta; }},
        {"posterior P(r=1), configured model", [](const ScoredFeature& r) { return r.p_relevant; }},
        {"sequential P(r=1 | run so far), configured model", [](const ScoredFeature& r) { return r.p_relevant_sequential; }},
        {"posterior P(r=1), configured model's kind, held out per participant",
         [&](const ScoredFeature& r) { return held_out.empty() ? std::nan("") : heldOut(r).p_relevant; }},
        {"sequential P(r=1 | run so far), configured model's kind, held out per participant",
         [&](const ScoredFeature& r) { return held_out.empty() ? std::nan("") : heldOut(r).p_relevant_sequential; }},
        {"posterior P(r=1), beta_authors, in-sample fit", [&](const ScoredFeature& r) { return posterior(fit_authors, r, BetaVariant::kAuthors); }},
        {"posterior P(r=1), beta_paper, in-sample fit", [&](const ScoredFeature& r) { return posterior(fit_paper, r, BetaVariant::kPaper); }},
    };
    std::set<std::string> features;
    for (const auto& r : rows) features.insert(r.feature);
    nlohmann::json auc = nlohmann::json::object();
    nlohmann::json log_loss = nlohmann::json::object();
    std::ofstream roc(o->out + "/roc.csv");
    roc.precision(17);
    roc << "score,feature,fpr,tpr\n";
    for (const auto& [name, score] : scores) {
      for (const std::string& feature : [&] { auto f = std::vector<std::string>(features.begin(), features.end()); f.push_back("all"); return f; }()) {
        std::vector<double> s;
        std::vector<bool> labels;
        for (const auto& r : rows) {
          if (feature != "all" && r.feature != feature) continue;
          const double value = score(r);
          if (std::isnan(value)) continue;
          s.push_back(value);
          labels.push_back(r.relevant);
        }
        const double area = rocAuc(s, labels);
        auc[name][feature] = std::isnan(area) ? nlohmann::json() : nlohmann::json(area);
        if (name.find("P(r=1") != std::string::npos && !s.empty()) {
          // How well the probabilities predict, not only rank: mean −ln P(the push's label).
          double loss = 0.0;
          for (size_t i = 0; i < s.size(); ++i) loss -= std::log(std::clamp(labels[i] ? s[i] : 1.0 - s[i], 1e-12, 1.0));
          log_loss[name][feature] = loss / static_cast<double>(s.size());
        }
        for (const RocPoint& p : rocCurve(s, labels)) roc << '"' << name << "\"," << feature << "," << p.false_positive_rate << "," << p.true_positive_rate << "\n";
      }
    }
    roc.close();
    // How much history the filter had: pushes per (participant, run).
    std::map<std::pair<int, std::string>, std::set<int>> run_pushes;
    for (const auto& r : rows) run_pushes[{r.participant, r.run}].insert(r.push);
    std::vector<double> per_run;
    for (const auto& [_, pushes] : run_pushes) per_run.push_back(static_cast<double>(pushes.size()));
    // What the filter makes of the one-feature runs, by class: how close each score comes to
    // 1 on relevant and 0 on irrelevant pushes, from the run's first and from its second push.
    nlohmann::json by_class = nlohmann::json::object();
    {
      std::map<std::string, std::array<double, 5>> sums;  // n, Σp, Σposterior, n from push 2, Σposterior from push 2
      for (const auto& r : rows) {
        if (r.known_count != 1 || r.status != CorrectionStatus::kConverged) continue;
        auto& a = sums[r.feature + (r.relevant ? " relevant" : " irrelevant")];
        a[0] += 1;
        a[1] += r.p_relevant;
        a[2] += r.p_relevant_sequential;
        if (r.run_position >= 1) {
          a[3] += 1;
          a[4] += r.p_relevant_sequential;
        }
      }
      for (const auto& [name, a] : sums) {
        by_class[name] = {{"pushes", static_cast<int>(a[0])},
                          {"mean_p_relevant", a[1] / a[0]},
                          {"mean_p_sequential", a[2] / a[0]},
                          {"pushes_from_second", static_cast<int>(a[3])},
                          {"mean_p_sequential_from_second", a[3] > 0 ? nlohmann::json(a[4] / a[3]) : nlohmann::json()}};
      }
    }
    const RelevanceFilterOptions& filter = config.learner.relevance;
    nlohmann::json summary = {
        {"data", o->data},
        {"pushes_read", data.pushes.size() + data.rejected.size()},
        {"pushes_scored", data.pushes.size()},
        {"rejected", data.rejected},
        {"rows", rows.size()},
        {"variant", toString(config.estimator.variant)},
        {"delta_phi", {{"max_abs_difference", max_dphi_error}, {"rows_over_1e-9", dphi_over}}},
        {"u_star_status", statuses},
        {"authors_u_star", {{"compared_rows", ratio.size()},
                            {"median_ratio_theirs_over_ours", median(ratio)},
                            {"q10_ratio", quantile(ratio, 0.1)},
                            {"q90_ratio", quantile(ratio, 0.9)},
                            {"share_theirs_smaller", ratio.empty() ? 0.0 : double(theirs_smaller) / ratio.size()}}},
        {"auc", auc},
        {"log_loss", log_loss},
        {"held_out", held_out_error.empty() ? nlohmann::json("each participant scored by fits to the other participants' pushes")
                                            : nlohmann::json("not scored: " + held_out_error)},
        {"sequential", {{"runs", per_run.size()},
                        {"median_pushes_per_run", median(per_run)},
                        {"min_pushes_per_run", per_run.empty() ? 0.0 : *std::min_element(per_run.begin(), per_run.end())},
                        {"max_pushes_per_run", per_run.empty() ? 0.0 : *std::max_element(per_run.begin(), per_run.end())},
                        {"one_feature_runs", by_class},
                        {"prior", filter.prior},
                        {"switch_probability", filter.switch_probability}}},
    };
    if (o->suggest) {
      const bool chance_held_out = o->chance_held_out || o->held_out;
      const RecordedSuggestions suggestions =
          suggestForRecordedRuns(data, task, config, o->held_out ? held_out : rows,
                                 config.learner.misspecification, chance_held_out);
      summary["misspecification"] = writeSuggestions(suggestions, config.learner.misspecification, o->out);
      summary["misspecification"]["chance_efficiency"] =
          chance_held_out ? nlohmann::json("each participant's, fitted on the other participants' pushes")
                          : nlohmann::json(config.relevance.chance_efficiency.rates);
      summary["misspecification"]["relevance_model"] =
          o->held_out ? "each participant's, fitted on the other participants' pushes" : "the inference config's";
      writeEfficiencies(suggestions.efficiencies, o->out + "/efficiencies.csv");
    }
    std::ofstream(o->out + "/summary.json") << summary.dump(2) << "\n";
    writeScoreReport(o->out, summary);
    std::cout << summary.dump(2) << "\n";
  });
}

}  // namespace phri::cli
