// phri plot-run: PNGs of one recorded run. The log is read here (θ̂, β̂ and P(r) per push, the
// plans and the executed path of the feature frame by FK, the torque monitor's signal by
// replaying the monitor for its bias) into DIR/run.json; tools/report/plot_run.py plots it.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include <phri/bus/run_log_reader.hpp>
#include <phri/config/sim_config.hpp>
#include <phri/driver/torque_monitor.hpp>
#include <phri/features/trajectory_kinematics.hpp>
#include <phri/inference/misspecification_monitor.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/data_paths.hpp>
#include <phri/util/error.hpp>
#include "commands.hpp"
#include "report_writer.hpp"

namespace phri::cli {
namespace {

std::vector<double> vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
std::vector<double> vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// Every series the plots need, times in s since the run's first ARM_STATUS.
nlohmann::json runSeries(const RunLog& run, const Task& task, const TorqueMonitorConfig& monitor_config,
                         const std::string& log_path) {
  if (run.arm.empty()) throw InputError(log_path, "has no ARM_STATUS messages: nothing to plot");
  const int64_t t0 = run.arm.front().utime;
  const auto sec = [t0](int64_t utime) { return 1e-6 * static_cast<double>(utime - t0); };
  TrajectoryKinematics frame(*task.robot, task.frame);
  const auto at = [&frame](const Eigen::VectorXd& q) { return vec3(frame.at(q, false).position); };

  nlohmann::json thetas = nlohmann::json::array();
  for (const ThetaState& s : run.thetas) {
    thetas.push_back({{"t", sec(s.utime)}, {"features", s.features}, {"theta", vec(s.theta)}, {"seq", s.seq},
                      {"interaction_seq", s.interaction_seq}});
  }
  // Per push: β̂ and P(r) of the known features, ρ = ‖u*‖²/‖u_H‖² of the known and the candidate
  // features (the misspecification monitor's evidence), null where a solve said nothing.
  nlohmann::json estimates = nlohmann::json::array();
  for (const BetaReport& r : run.estimates) {
    const auto rho = [&r](const FeatureEstimate& f) {
      const auto value = pushEfficiency(f, r.estimate.u_h_norm2);
      return value ? nlohmann::json(*value) : nlohmann::json();
    };
    nlohmann::json features = nlohmann::json::object(), candidates = nlohmann::json::object();
    for (const FeatureEstimate& f : r.estimate.features) {
      features[f.name] = {{"beta", f.beta}, {"p_relevant", f.p_relevant}, {"status", toString(f.status())}, {"rho", rho(f)}};
    }
    for (const FeatureEstimate& f : r.estimate.candidates) candidates[f.name] = {{"rho", rho(f)}};
    estimates.push_back({{"t", sec(r.utime)}, {"interaction_seq", r.interaction_seq}, {"features", features},
                         {"candidates", candidates}});
  }
  // The misspecification monitor's verdict after each push (MISSPECIFICATION).
  nlohmann::json verdicts = nlohmann::json::array();
  for (const MisspecificationReport& m : run.verdicts) {
    verdicts.push_back({{"t", sec(m.utime)}, {"interaction_seq", m.interaction_seq}, {"alarm", m.verdict.alarm},
                        {"suggestion", m.verdict.suggestion}, {"candidate_evidence", m.verdict.candidate_evidence},
                        {"known_evidence", m.verdict.known_evidence}, {"chance", m.verdict.chance},
                        {"evidence_pushes", m.verdict.evidence_pushes}});
  }
  std::map<int64_t, nlohmann::json> pushes;  // by seq: start, end, where the feature frame was
  for (const InteractionEvent& e : run.interactions) {
    auto& p = pushes[e.seq];
    if (p.is_null()) p = {{"seq", e.seq}, {"start", sec(e.utime)}, {"end", sec(e.utime)}, {"position", at(e.q)}};
    p["end"] = sec(e.utime);
  }
  nlohmann::json push_list = nlohmann::json::array();
  for (const auto& [seq, p] : pushes) push_list.push_back(p);

  nlohmann::json plans = nlohmann::json::array();
  for (const TimedPlan& p : run.plans) {
    nlohmann::json positions = nlohmann::json::array();
    for (int i = 0; i < p.trajectory.numWaypoints(); ++i) positions.push_back(at(p.trajectory.waypoints.row(i).transpose()));
    plans.push_back({{"plan_id", p.plan_id}, {"t", sec(p.start_utime)}, {"positions", positions}});
  }

  // The torque monitor's signal u = τ_ext − bias, with the bias the monitor measured on this run.
  TorqueMonitor monitor(task.robot->dof(), monitor_config);
  for (const ArmStatus& s : run.arm) {
    monitor.process(s);
    if (monitor.biasReady()) break;
  }
  const Eigen::VectorXd bias = monitor.biasReady() ? monitor.bias() : Eigen::VectorXd::Zero(task.robot->dof());
  nlohmann::json t = nlohmann::json::array(), u = nlohmann::json::array(), executed = nlohmann::json::array(),
                 executed_t = nlohmann::json::array(), mode = nlohmann::json::array();
  const size_t stride = std::max<size_t>(1, run.arm.size() / 2000);  // the path needs no more points
  for (size_t i = 0; i < run.arm.size(); ++i) {
    const ArmStatus& s = run.arm[i];
    t.push_back(sec(s.utime));
    u.push_back(vec(s.tau_external - bias));
    mode.push_back(toString(s.mode));
    if (i % stride == 0 || i + 1 == run.arm.size()) {
      executed_t.push_back(sec(s.utime));
      executed.push_back(at(s.q));
    }
  }
  nlohmann::json objects = nlohmann::json::array();
  for (const SceneObject& o : task.scene.objects) {
    const Eigen::Matrix3d r = o.pose.linear();
    const nlohmann::json rotation = {vec3(r.row(0).transpose()), vec3(r.row(1).transpose()), vec3(r.row(2).transpose())};
    objects.push_back({{"name", o.name}, {"shape", shapeName(o.shape)}, {"position", vec3(o.pose.translation())},
                       {"rotation", rotation},
                       {"half_extents", vec3(o.half_extents)}, {"radius", o.radius}, {"length", o.length},
                       {"collision", o.collision}});
  }
  nlohmann::json goal = task.goal_position ? nlohmann::json(vec3(*task.goal_position))
                                           : task.goal_joints ? nlohmann::json(at(*task.goal_joints)) : nlohmann::json();
  return {{"log", log_path},
          {"task", task.source},
          {"feature_frame_link", task.robot->link(task.frame.link).name},
          {"duration", sec(run.arm.back().utime)},
          {"theta", thetas},
          {"estimates", estimates},
          {"misspecification", verdicts},
          {"pushes", push_list},
          {"plans", plans},
          {"executed", {{"t", executed_t}, {"positions", executed}}},
          {"start", at(task.start)},
          {"goal", goal},
          {"scene", objects},
          {"torque", {{"t", t},
                      {"u", u},
                      {"mode", mode},
                      {"joints", task.robot->movableJointNames()},
                      {"bias", vec(bias)},
                      {"bias_measured", monitor.biasReady() && monitor_config.bias.size() == 0},
                      {"thresholds", vec(monitor_config.thresholds)},
                      {"release_fraction", monitor_config.release_fraction}}},
          {"undecodable_messages", run.undecodable}};
}

}  // namespace

void addPlotRunCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("plot-run", "PNGs of one recorded run: θ̂ over time, β̂ and P(r) per push, the "
                                             "feature frame's path planned and executed, the torque monitor's signal");
  struct Options {
    std::string log, task, out, monitor, prefix;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--log", o->log, "LCM log of the run (lcm-logger)")->required();
  cmd->add_option("--task", o->task, "task YAML the run used")->required();
  cmd->add_option("--out", o->out, "directory for run.json and the PNGs")->required();
  cmd->add_option("--monitor-config", o->monitor, "the run's torque monitor config (default: the shipped torque_monitor.yaml)");
  cmd->add_option("--channel-prefix", o->prefix, "prefix of the run's channels");
  cmd->footer("Prints {\"series\": DIR/run.json, \"plots\": [PNG, ...]}. Exit code 2 on bad input, 1 when the plots "
              "could not be made (python3 with matplotlib is needed).");
  cmd->callback([o] {
    const Task task = loadTask(o->task);
    const TorqueMonitorConfig monitor =
        loadTorqueMonitorConfig(o->monitor.empty() ? dataPath("config/torque_monitor.yaml") : o->monitor).monitor;
    if (monitor.thresholds.size() != task.robot->dof()) {
      throw InputError(o->monitor.empty() ? "torque_monitor.yaml" : o->monitor,
                       "has " + std::to_string(monitor.thresholds.size()) + " thresholds for a " +
                           std::to_string(task.robot->dof()) + "-joint robot");
    }
    const RunLog run = readRunLog(o->log, task.robot->dof(), Channels{o->prefix});
    const nlohmann::json series = runSeries(run, task, monitor, o->log);
    std::error_code error;
    std::filesystem::create_directories(o->out, error);
    const std::string json_path = o->out + "/run.json";
    std::ofstream file(json_path);
    if (error || !(file << series.dump() << "\n")) throw InputError(o->out, "cannot write run.json there");
    file.close();
    const std::vector<std::string> plots = {"theta.png", "pushes.png", "path.png", "torque.png"};
    for (const auto& name : plots) std::filesystem::remove(o->out + "/" + name);
    if (!runReportScript("plot_run.py", "'" + json_path + "' '" + o->out + "'")) std::exit(1);
    nlohmann::json made = nlohmann::json::array();
    for (const auto& name : plots) {
      if (!std::filesystem::exists(o->out + "/" + name)) {
        std::cerr << "phri: plot_run.py made no " << name << "\n";
        std::exit(1);
      }
      made.push_back(o->out + "/" + name);
    }
    std::cout << nlohmann::json{{"series", json_path}, {"plots", made}}.dump(2) << "\n";
  });
}

}  // namespace phri::cli
