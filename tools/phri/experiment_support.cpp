#include "experiment_support.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include <phri/util/data_paths.hpp>
#include "report_writer.hpp"

namespace phri::cli {
namespace {

std::string clock(double seconds) {
  const int s = static_cast<int>(seconds + 0.5);
  char text[32];
  std::snprintf(text, sizeof text, "%02d:%02d", s / 60, s % 60);
  return text;
}

}  // namespace

void addExperimentOptions(CLI::App& cmd, ExperimentOptions& o, int default_trials) {
  o.trials = default_trials;
  cmd.add_option("--participants", o.participants, "simulated participants (default 12)")->check(CLI::Range(1, 1000));
  cmd.add_option("--trials", o.trials, "trials per participant and condition")->check(CLI::Range(1, 100));
  cmd.add_option("--seed", o.seed, "seed of every random number (same seed, same numbers)");
  cmd.add_option("--out", o.out, "output directory")->required();
  cmd.add_option("--task", o.task, "task YAML (default: deploy/tasks/study.yaml, the posture of the authors' study)")
      ->check(CLI::ExistingFile);
  cmd.add_option("--config", o.config_dir, "directory of the services' configs (default: deploy/config)")
      ->check(CLI::ExistingDirectory);
  cmd.add_flag("--no-report", o.no_report, "write the CSVs and summary.json only: no plots, no report.md");
  cmd.add_option("--person-model", o.person_model, "simulated people: calibrated (fitted to real pushes) or wrench "
                                                   "(the first model); default: human_sim.yaml's person_model")
      ->check(CLI::IsMember({"calibrated", "wrench"}));
  cmd.add_option("--people", o.people, "people file for calibrated people (default: human_sim.yaml's people)")
      ->check(CLI::ExistingFile);
}

std::string experimentTask(const ExperimentOptions& o) { return o.task.empty() ? dataPath("tasks/study.yaml") : o.task; }
std::string experimentConfigDir(const ExperimentOptions& o) { return o.config_dir.empty() ? dataPath("config") : o.config_dir; }

ProgressBar::ProgressBar(std::string what, int total)
    : what_(std::move(what)), total_(total), start_(std::chrono::steady_clock::now()) {
  update(0);
}

void ProgressBar::update(int done) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const int width = 30;
  const int filled = total_ > 0 ? width * done / total_ : width;
  const std::string eta = done > 0 ? clock(elapsed / done * (total_ - done)) : "--:--";
  std::cerr << "\r" << what_ << " [" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << done << "/"
            << total_ << "  elapsed " << clock(elapsed) << "  ETA " << eta << std::flush;
}

void ProgressBar::finish() { std::cerr << "\n"; }

void writeParticipantsCsv(const std::vector<Participant>& participants, const std::string& dir) {
  std::ofstream people(dir + "/participants.csv");
  people.precision(17);
  people << "participant,skill,magnitude_noise,force,grip_offset_x,grip_offset_y,grip_offset_z,tolerance\n";
  for (const auto& p : participants) {
    people << p.id << "," << p.skill << "," << p.magnitude_noise << "," << p.force << "," << p.grip_offset.x() << ","
           << p.grip_offset.y() << "," << p.grip_offset.z() << "," << p.tolerance << "\n";
  }
}

void writeEfficiencies(const std::vector<EfficiencySample>& samples, const std::string& path) {
  std::ofstream out(path);
  out.precision(17);
  out << "push,feature,corrected,rho\n";
  for (const EfficiencySample& s : samples) out << s.push << "," << s.feature << "," << s.corrected << "," << s.rho << "\n";
}

void runExperimentReport(const std::string& kind, const std::string& dir) {
  if (!runReportScript("experiment_report.py", kind + " '" + dir + "'")) {
    throw std::runtime_error("experiment_report.py could not write " + dir + "/report.md");
  }
}

}  // namespace phri::cli
