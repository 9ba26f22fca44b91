// phri infer, phri fit-relevance.
#include <algorithm>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include <phri/config/inference_config.hpp>
#include <phri/experiment/push_inference.hpp>
#include <phri/formats/trajectory_file.hpp>
#include <phri/inference/relevance_fit.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/error.hpp>
#include "commands.hpp"

namespace phri::cli {
namespace {

nlohmann::json thetaJson(const std::vector<std::string>& names, const Eigen::VectorXd& theta) {
  nlohmann::json out = nlohmann::json::object();
  for (size_t i = 0; i < names.size(); ++i) out[names[i]] = theta[i];
  return out;
}

/// A comma-separated file with a header line (no quoting: phri's own CSVs have none in these
/// columns). Every row has as many cells as the header; blank lines are skipped.
struct CsvFile {
  struct Row {
    std::string where;  ///< "path:line"
    std::vector<std::string> cells;
  };
  std::vector<std::string> header;
  std::vector<Row> rows;
  /// Index of the column named `name`, -1 if there is none.
  int column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  }
};

std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream row(line);
  for (std::string cell; std::getline(row, cell, ',');) {
    cell.erase(0, cell.find_first_not_of(" \t"));
    cell.erase(cell.find_last_not_of(" \r\t") + 1);
    cells.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

CsvFile readCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the file");
  CsvFile file;
  std::string line;
  if (!std::getline(in, line)) throw InputError(path, "is empty (expected a header line)");
  file.header = splitCells(line);
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \r\t") == std::string::npos) continue;
    CsvFile::Row row{path + ":" + std::to_string(number), splitCells(line)};
    if (row.cells.size() != file.header.size()) {
      throw InputError(row.where, "has " + std::to_string(row.cells.size()) + " columns, the header " +
                                      std::to_string(file.header.size()));
    }
    file.rows.push_back(std::move(row));
  }
  return file;
}

/// efficiencies.csv: feature, corrected, rho per (push, feature).
/// `need_push`: the rival fits group the rows by push, so the file must have a push column.
std::vector<EfficiencySample> readEfficiencies(const std::string& path, bool need_push) {
  const CsvFile file = readCsv(path);
  const int col_feature = file.column("feature"), col_corrected = file.column("corrected"), col_rho = file.column("rho");
  const int col_push = file.column("push");
  if (col_feature < 0 || col_corrected < 0 || col_rho < 0) {
    throw InputError(path + ":1", "header must name the columns feature, corrected and rho");
  }
  if (need_push && col_push < 0) {
    throw InputError(path + ":1", "has no push column, which the rival fits need (or pass --rivals false)");
  }
  std::vector<EfficiencySample> samples;
  for (const CsvFile::Row& row : file.rows) {
    EfficiencySample sample;
    sample.feature = row.cells[col_feature];
    sample.corrected = row.cells[col_corrected];
    if (sample.feature.empty()) throw InputError(row.where, "empty feature name");
    sample.rho = parseNumberList(row.cells[col_rho], row.where + ": rho")[0];
    if (!(sample.rho >= 0.0 && sample.rho <= 1.0)) throw InputError(row.where, "rho must be in [0, 1], got " + row.cells[col_rho]);
    if (col_push >= 0) {
      const double push = parseNumberList(row.cells[col_push], row.where + ": push")[0];
      if (!(push >= 0.0) || push != static_cast<int>(push)) throw InputError(row.where, "push must be a non-negative integer, got " + row.cells[col_push]);
      sample.push = static_cast<int>(push);
    }
    samples.push_back(sample);
  }
  return samples;
}

}  // namespace

void addInferCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("infer", "β̂, P(relevant) and both θ̂ updates for one push on a trajectory");
  struct Options {
    std::string task, trajectory, push, known, theta, config;
    double push_time = 0.0;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--task", o->task, "task YAML")->required();
  cmd->add_option("--trajectory", o->trajectory, "trajectory JSON being tracked (ξ_R)")->required();
  cmd->add_option("--push-time", o->push_time, "trajectory time of the push, s")->required();
  cmd->add_option("--push", o->push, "u_H: joint torques u1,...,un, N·m")->required();
  cmd->add_option("--known", o->known, "the robot's hypothesis space f1,f2,... (default: every learnable task feature)");
  cmd->add_option("--theta", o->theta, "θ̂ before the push, one per known feature (default: zeros)");
  cmd->add_option("--config", o->config, "inference config YAML (default: the shipped deploy/config/inference.yaml)");
  cmd->callback([o] {
    const Task task = loadTask(o->task);
    const Trajectory plan = readTrajectoryFile(o->trajectory);
    const InferenceConfig config = loadInferenceConfig(o->config.empty() ? defaultInferenceConfigPath() : o->config);
    const std::vector<std::string> known = o->known.empty() ? std::vector<std::string>{} : parseNameList(o->known);
    const Eigen::VectorXd theta = o->theta.empty() ? Eigen::VectorXd() : parseNumberList(o->theta, "--theta");
    PushInference result;
    try {
      result = inferPush(task, plan, o->push_time, parseNumberList(o->push, "--push"), known, theta, config);
    } catch (const InputError& e) {  // the inputs by their command-line names
      const std::map<std::string, std::string> option{{"plan", o->trajectory}, {"u_h", "--push"}, {"theta", "--theta"}};
      const auto it = option.find(e.input());
      if (it == option.end()) throw;
      throw InputError(it->second, e.problem());
    }
    const PushEstimate& estimate = result.estimate;
    const auto& names = result.features;

    nlohmann::json features = nlohmann::json::object();
    for (const FeatureEstimate& f : estimate.features) {
      features[f.name] = {{"delta_phi", f.delta_phi},
                          {"u_star", std::vector<double>(f.u_star.data(), f.u_star.data() + f.u_star.size())},
                          {"u_star_norm2", f.u_star_norm2},
                          {"u_h_norm2", estimate.u_h_norm2},
                          {"beta", f.beta},
                          {"p_relevant", f.p_relevant},
                          {"status", toString(f.status())},
                          {"iterations", f.correction.iterations},
                          {"constraint_residual", f.correction.constraint_residual},
                          {"stationarity", f.correction.stationarity}};
    }
    nlohmann::json out = {{"features", features},
                          {"theta_fixed", thetaJson(names, result.theta_fixed)},
                          {"theta_adaptive", thetaJson(names, result.theta_adaptive)},
                          {"variant", toString(config.estimator.variant)},
                          {"solver", config.estimator.solver},
                          {"window_start", estimate.window_start ? nlohmann::json(*estimate.window_start) : nlohmann::json()}};
    std::cout << out.dump(2) << "\n";
  });
}

void addFitRelevanceCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("fit-relevance", "maximum-likelihood χ² fits of P(β̂ | r) per feature (and per hypothesis-space "
                                                  "size K) from labelled samples");
  auto samples_path = std::make_shared<std::string>();
  auto efficiencies_path = std::make_shared<std::string>();
  auto out_path = std::make_shared<std::string>();
  auto variant_text = std::make_shared<std::string>("authors");
  auto default_feature = std::make_shared<std::string>();
  auto min_per_k = std::make_shared<int>(20);
  auto rivals = std::make_shared<bool>(true);
  cmd->add_option("--samples", *samples_path,
                  "CSV with columns feature,relevant,beta and optionally k (or known_count: the hypothesis-space size K) "
                  "and status (rows not 'converged' are skipped)")->required();
  cmd->add_option("--efficiencies", *efficiencies_path,
                  "CSV with columns feature,corrected,rho (efficiencies.csv of score-recorded or experiment offline): also "
                  "fit each feature's chance efficiency, the mean rho of the pushes about other features that changed it");
  cmd->add_option("--rivals", *rivals,
                  "with --efficiencies: also fit P(rival strength | r) per feature, the relevance model's rival evidence "
                  "(docs/relevance.md; needs the push column; default true)");
  cmd->add_option("--out", *out_path, "relevance model YAML to write");
  cmd->add_option("--variant", *variant_text, "the β̂ variant the samples were computed with (authors, paper)");
  cmd->add_option("--default", *default_feature, "also write this feature's fits as the default for features without their own");
  cmd->add_option("--min-samples-per-k", *min_per_k,
                  "samples of each r a (feature, K) needs for fits of its own; fewer: that K uses the feature's pooled fit (default 20)");
  cmd->callback([=] {
    const BetaVariant variant = parseBetaVariant(*variant_text, "--variant");
    const CsvFile file = readCsv(*samples_path);
    const int col_feature = file.column("feature"), col_relevant = file.column("relevant"), col_beta = file.column("beta");
    const int col_k = file.column("k") >= 0 ? file.column("k") : file.column("known_count");
    const int col_status = file.column("status");
    if (col_feature < 0 || col_relevant < 0 || col_beta < 0) {
      throw InputError(*samples_path + ":1", "header must name the columns feature, relevant and beta");
    }
    std::vector<RelevanceSample> samples;
    for (const CsvFile::Row& row : file.rows) {
      const std::vector<std::string>& cells = row.cells;
      if (col_status >= 0 && cells[col_status] != "converged") continue;
      RelevanceSample sample;
      const std::string& relevant = cells[col_relevant];
      if (relevant != "0" && relevant != "1") throw InputError(row.where, "relevant must be 0 or 1, got '" + relevant + "'");
      sample.relevant = relevant == "1";
      sample.beta = parseNumberList(cells[col_beta], row.where + ": beta")[0];
      if (!(sample.beta > 0.0)) throw InputError(row.where, "beta must be positive for a χ² fit, got " + cells[col_beta]);
      sample.feature = cells[col_feature];
      if (sample.feature.empty()) throw InputError(row.where, "empty feature name");
      if (col_k >= 0) {
        const double k = parseNumberList(cells[col_k], row.where + ": k")[0];
        if (!(k >= 1.0) || k != static_cast<int>(k)) throw InputError(row.where, "k must be a positive integer, got " + cells[col_k]);
        sample.k = static_cast<int>(k);
      }
      samples.push_back(sample);
    }
    RelevanceFitOptions options;
    options.variant = variant;
    options.min_samples_per_k = *min_per_k;
    options.source = *samples_path;
    if (options.min_samples_per_k < 2) throw InputError("--min-samples-per-k", "must be at least 2");
    RelevanceFitResult fit = fitRelevance(samples, options);
    if (!default_feature->empty()) {
      const auto it = fit.model.features.find(*default_feature);
      if (it == fit.model.features.end()) throw InputError("--default", "no samples of feature '" + *default_feature + "'");
      fit.model.fallback = it->second;
    }
    std::string chance_note;
    if (!efficiencies_path->empty()) {
      const std::vector<EfficiencySample> efficiencies = readEfficiencies(*efficiencies_path, *rivals);
      fit.model.chance_efficiency.rates = fitChanceEfficiency(efficiencies, *efficiencies_path);
      fit.report["chance_efficiency"] = fit.model.chance_efficiency.rates;
      chance_note = "\nchance_efficiency: mean push efficiency of the pushes about other features that changed it, from " + *efficiencies_path + ".";
      if (*rivals) {
        fit.model.rivals = fitRivalStrength(efficiencies, fit.model, *efficiencies_path);
        for (const auto& [name, r] : fit.model.rivals) {
          fit.report["rival_strength"][name] = {{"relevant", {{"mean", r.relevant.mean}, {"sd", r.relevant.sd}}},
                                                {"irrelevant", {{"mean", r.irrelevant.mean}, {"sd", r.irrelevant.sd}}}};
        }
        chance_note += "\nrival_strength: normals of ln max over the other features g of max(ρ_g, 1e-3)/c_g, per r, from the same pushes.";
      }
    }
    if (!out_path->empty()) {
      fit.model.save(*out_path, "P(β̂ | r): maximum-likelihood χ² fits (loc 0) by `phri fit-relevance`\nfrom " +
                                    *samples_path + ", β̂ variant " + toString(variant) + "; by_k: fits per hypothesis-space size K." +
                                    chance_note);
    }
    std::cout << nlohmann::json{{"variant", toString(variant)}, {"fits", fit.report}}.dump(2) << "\n";
  });
}

}  // namespace phri::cli
