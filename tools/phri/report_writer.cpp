#include "report_writer.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

#include <phri/formats/trajectory_file.hpp>

namespace phri::cli {
namespace {

std::string scriptPath(const std::string& name) {
  for (const std::string& dir : {std::string(PHRI_SOURCE_DIR) + "/tools/report", std::string(PHRI_INSTALLED_REPORT_DIR)}) {
    if (std::filesystem::exists(dir + "/" + name)) return dir + "/" + name;
  }
  return "";
}

std::string fixed(const nlohmann::json& value, int digits) {
  if (!value.is_number()) return "–";
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value.get<double>();
  return out.str();
}

}  // namespace

bool runReportScript(const std::string& name, const std::string& arguments) {
  const std::string script = scriptPath(name);
  if (script.empty()) {
    std::cerr << "phri: report script " << name << " not found: plots skipped\n";
    return false;
  }
  // Debian's python3 carries matplotlib (deploy/install-deps.sh); a virtualenv's may not.
  const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string command = python + " '" + script + "' " + arguments;
  if (std::system(command.c_str()) != 0) {
    std::cerr << "phri: " << name << " failed (python3 with matplotlib needed): plots skipped\n";
    return false;
  }
  return true;
}

namespace {

/// score-recorded --suggest: the alarm's false-alarm rate, its rate per corrected feature and
/// the confusion table of what it named (the summary's "misspecification").
void writeMisspecificationSection(std::ostringstream& md, const nlohmann::json& m) {
  const auto& o = m["options"];
  md << "## Misspecification alarm\n\n"
     << "The monitor over each run (docs/misspecification.md): alarm when every known feature's posterior stays below "
     << o["alarm_below"] << " for " << o["alarm_after"] << " push(es) (" << o["unexplained_after"]
     << " when it names no candidate)";
  if (o["alarm_below_if_explained"].get<double>() > 0.0) {
    md << ", or below " << o["alarm_below_if_explained"] << " while a candidate is suggested";
  }
  md << "; the suggestion is the candidate whose mean share of "
     << "the first " << o["evidence_pushes"] << " pushes (at least " << o["explain_min"] << ") is the most above its chance "
     << "efficiency. Chance efficiencies: ";
  if (m["chance_efficiency"].is_string()) {
    md << m["chance_efficiency"].get<std::string>();
  } else if (m["chance_efficiency"].empty()) {
    md << "none in the model (the largest share is named)";
  } else {
    std::string sep;
    for (const auto& [feature, rate] : m["chance_efficiency"].items()) {
      md << sep << feature << " " << fixed(rate.get<double>(), 3);
      sep = ", ";
    }
  }
  if (m.contains("relevance_model")) md << ". Relevance model: " << m["relevance_model"].get<std::string>();
  const int relevant = m["relevant_runs"].get<int>(), false_alarms = m["false_alarms"].get<int>();
  md << ".\n\nFalse alarms on runs whose correction was relevant: " << false_alarms << " of " << relevant;
  if (relevant > 0) md << " (" << fixed(100.0 * false_alarms / relevant, 1) << " %)";
  md << ".\n\n| corrected (not known) | runs | alarms | within 3 pushes |\n|---|---|---|---|\n";
  for (const auto& [corrected, c] : m["irrelevant"].items()) {
    md << "| " << corrected << " | " << c["runs"] << " | " << c["alarms"] << " | " << c["alarms_within_3"] << " |\n";
  }
  std::set<std::string> named;
  for (const auto& [_, row] : m["confusion_alarmed"].items()) {
    for (const auto& [suggested, __] : row.items()) named.insert(suggested);
  }
  md << "\nWhat the alarmed runs named (rows: what the person corrected):\n\n| corrected |";
  for (const auto& n : named) md << " " << n << " |";
  md << "\n|---|";
  for (size_t i = 0; i < named.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& [corrected, row] : m["confusion_alarmed"].items()) {
    md << "| " << corrected << " |";
    for (const auto& n : named) md << " " << (row.contains(n) ? std::to_string(row[n].get<int>()) : std::string("–")) << " |";
    md << "\n";
  }
  md << "\n";
}

}  // namespace

void writeScoreReport(const std::string& dir, const nlohmann::json& s) {
  const bool plots = runReportScript("plot_scores.py", "'" + dir + "'");
  std::ostringstream md;
  md << "# Recorded pushes re-scored by phri\n\n"
     << "Data: `" << s["data"].get<std::string>() << "` — " << s["pushes_scored"] << " of " << s["pushes_read"]
     << " pushes scored (" << s["rejected"].size() << " skipped), " << s["rows"]
     << " (push, known feature) rows. P(r | β̂) from the `" << s["variant"].get<std::string>() << "` β̂ variant.\n\n";
  md << "## ΔΦ against the authors' logged values\n\n"
     << "Largest |ΔΦ_ours − ΔΦ_theirs| over all rows: " << std::scientific << std::setprecision(2)
     << s["delta_phi"]["max_abs_difference"].get<double>() << "; rows over 1e-9: " << s["delta_phi"]["rows_over_1e-9"] << ".\n\n";
  md << "## u*_H\n\nOutcome of our solver per row: ";
  for (const auto& [status, count] : s["u_star_status"].items()) md << "`" << status << "` " << count << "; ";
  const auto& u = s["authors_u_star"];
  md << "\n\nThe authors' u* came from 10 SLSQP iterations started at u = 0. The ‖u*‖² their β̂ implies "
     << "(β̂ = K x / (2(‖u_H‖² − x)) solved for x), divided by our converged ‖u*‖²: median " << fixed(u["median_ratio_theirs_over_ours"], 3)
     << ", 10th–90th percentile " << fixed(u["q10_ratio"], 3) << "–" << fixed(u["q90_ratio"], 3) << "; theirs is smaller on "
     << fixed(u["share_theirs_smaller"].get<double>() * 100.0, 1) << "% of " << u["compared_rows"]
     << " rows. A smaller ‖u*‖² than the minimum means their u* did not reach the constraint: "
     << "their β̂ is then too small.\n\n";
  md << "## Relevance detection (ROC AUC)\n\n| score | ";
  std::vector<std::string> features;
  for (const auto& [feature, _] : s["auc"].begin().value().items()) features.push_back(feature);
  for (const auto& f : features) md << f << " | ";
  md << "\n|---|";
  for (size_t i = 0; i < features.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& [score, by_feature] : s["auc"].items()) {
    md << "| " << score << " | ";
    for (const auto& f : features) md << fixed(by_feature[f], 3) << " | ";
    md << "\n";
  }
  md << "\nIn-sample fits are fitted and evaluated on the same rows (optimistic); the raw β̂ rows rank by β̂ itself.\n\n";
  if (s.contains("sequential")) {
    const auto& q = s["sequential"];
    md << "## Per-push vs sequential relevance\n\n"
       << "The sequential score is the relevance filter's posterior at each push given the earlier pushes of the same "
       << "participant and run (prior " << q["prior"] << ", switch probability " << q["switch_probability"] << "). "
       << q["runs"] << " runs hold " << q["min_pushes_per_run"] << "–" << q["max_pushes_per_run"]
       << " pushes (median " << q["median_pushes_per_run"] << "): the first push of every run is scored as per push "
       << "(with the filter's prior), so the difference between the two rows of the table comes from later pushes only.\n\n";
    if (q.contains("one_feature_runs") && !q["one_feature_runs"].empty()) {
      md << "One-feature robots (K = 1), converged pushes, mean scores by class:\n\n"
         << "| class | pushes | P(r=1\\|β̂) per push | posterior | pushes from the second | posterior from the second |\n"
         << "|---|---|---|---|---|---|\n";
      for (const auto& [name, c] : q["one_feature_runs"].items()) {
        md << "| " << name << " | " << c["pushes"].get<int>() << " | " << fixed(c["mean_p_relevant"].get<double>(), 3) << " | "
           << fixed(c["mean_p_sequential"].get<double>(), 3) << " | " << c["pushes_from_second"].get<int>() << " | "
           << (c["mean_p_sequential_from_second"].is_null() ? std::string("–") : fixed(c["mean_p_sequential_from_second"].get<double>(), 3))
           << " |\n";
      }
      md << "\n";
    }
  }
  if (s.contains("misspecification")) writeMisspecificationSection(md, s["misspecification"]);
  if (plots) {
    md << "## Plots\n\n"
       << "![per-push vs sequential ROC](roc_sequential.png)\n\n"
       << "![β̂ distributions](beta_histograms.png)\n\n"
       << "![ours vs theirs](beta_scatter.png)\n\n"
       << "![ROC](roc.png)\n";
  } else {
    md << "(Plots were not made: python3 with matplotlib was not available.)\n";
  }
  writeFileAtomically(dir + "/report.md", md.str());
}

}  // namespace phri::cli
