// Writes the seed inputs that are not files of the repository: one encoded LCM message of every
// type the services decode (built from the shipped task by the same toLcm the services publish
// with), a trajectory file, state files of the θ-learner and the planner, and a recorded-push
// file in the pilot data's schema (synthetic: zero push, so `deformed` equals `plan`).
// Usage: fuzz_seeds OUT_DIR (makes OUT_DIR/<harness>/...).
#include <phri/estop_t.hpp>
#include <phri/feature_accept_t.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include <phri/bus/lcm_arm.hpp>
#include <phri/bus/lcm_inference.hpp>
#include <phri/bus/lcm_task.hpp>
#include <phri/formats/trajectory_file.hpp>
#include <phri/inference/learner_node.hpp>
#include <phri/task/task_file.hpp>

namespace fs = std::filesystem;

namespace {

template <class Message>
void writeMessage(const fs::path& dir, const std::string& name, const Message& msg) {
  std::vector<uint8_t> bytes(static_cast<size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  std::ofstream(dir / (name + ".lcm"), std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                                               static_cast<std::streamsize>(bytes.size()));
}

void writeText(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_seeds OUT_DIR\n");
    return 2;
  }
  const fs::path out = argv[1];
  for (const char* harness : {"lcm_messages", "trajectory_file", "state_files", "recorded_pushes"}) {
    fs::create_directories(out / harness);
  }
  using namespace phri;
  const Task task = loadTask(PHRI_SOURCE_DIR "/deploy/tasks/default.yaml");
  const int dof = task.robot->dof();
  const Trajectory line = task.straightLine();

  // Messages.
  const fs::path messages = out / "lcm_messages";
  ArmStatus status;
  status.utime = 1000000;
  status.seq = 3;
  status.q = task.start;
  status.dq = status.tau_measured = status.tau_external = Eigen::VectorXd::Zero(dof);
  writeMessage(messages, "arm_status", lcmio::toLcm(status, task.robot->movableJointNames()));
  TimedPlan plan{7, 1000000, line};
  writeMessage(messages, "trajectory", lcmio::toLcm(plan, 1000000));
  TimedWrench wrench;
  wrench.utime = 2000000;
  wrench.link = "j2s7s300_link_7";
  wrench.force = Eigen::Vector3d(0, 0, 10);
  wrench.duration = 0.5;
  writeMessage(messages, "human_wrench", lcmio::toLcm(wrench));
  InteractionEvent event;
  event.utime = 2000000;
  event.seq = 1;
  event.plan_id = 7;
  event.trajectory_time = 1.0;
  event.u_h = Eigen::VectorXd::Constant(dof, 0.5);
  event.q = task.start;
  event.phase = InteractionEvent::Phase::kEnd;
  writeMessage(messages, "interaction", lcmio::toLcm(event));
  estop_t estop;
  estop.utime = 3000000;
  estop.engage = true;
  estop.source = "phri estop";
  estop.reason = "operator";
  writeMessage(messages, "estop", estop);
  BetaReport report;
  report.utime = 2000000;
  report.interaction_seq = 1;
  report.plan_id = 7;
  report.trajectory_time = 1.0;
  report.estimate.window_start = 3;
  report.estimate.u_h_norm2 = 1.75;
  FeatureEstimate table;
  table.name = "table";
  table.delta_phi = -0.1;
  table.u_star = Eigen::VectorXd::Constant(dof, 0.1);
  table.u_star_norm2 = 0.07;
  table.beta = 2.0;
  table.p_relevant = 0.8;
  table.correction.status = CorrectionStatus::kConverged;
  report.estimate.features = {table};
  FeatureEstimate cup = table;
  cup.name = "cup";
  report.estimate.candidates = {cup};
  report.estimate.goal = line.waypoints.row(line.numWaypoints() - 1).transpose();
  writeMessage(messages, "beta_estimate", lcmio::toLcm(report));
  ThetaState theta;
  theta.utime = 2000000;
  theta.seq = 2;
  theta.interaction_seq = 1;
  theta.features = {"efficiency", "table"};
  theta.theta = Eigen::Vector2d(1.0, 0.3);
  theta.p_relevant = Eigen::Vector2d(0.5, 0.8);
  theta.p_sequential = Eigen::Vector2d(0.5, 0.7);
  writeMessage(messages, "theta", lcmio::toLcm(theta));
  writeMessage(messages, "heartbeat", lcmio::makeHeartbeat(1000000, "phri-planner", heartbeat_t::STATE_RUNNING, 7, "tracking"));
  MisspecificationVerdict verdict;
  verdict.alarm = true;
  verdict.suggestion = "cup";
  verdict.pushes = verdict.pushes_below = verdict.evidence_pushes = 1;
  verdict.candidate_evidence = {{"cup", 0.7}, {"human", 0.2}};
  verdict.known_evidence = {{"table", 0.1}};
  verdict.chance = {{"cup", 0.05}, {"human", 0.27}, {"table", 0.14}};
  writeMessage(messages, "misspecification", lcmio::toLcm(verdict, 2000000, 1));
  feature_accept_t accept;
  accept.utime = 4000000;
  accept.name = "cup";
  accept.source = "phri accept-feature";
  writeMessage(messages, "feature_accept", accept);

  TaskSwitch task_switch;
  task_switch.utime = 5000000;
  task_switch.task_id = 3;
  task_switch.name = "return";
  task_switch.goal_joints = task.start;
  task_switch.known = {"table"};
  task_switch.initial_theta = Eigen::VectorXd::Zero(1);
  writeMessage(messages, "task_joints", lcmio::toLcm(task_switch));
  task_switch.goal_joints.reset();
  task_switch.goal_position = Eigen::Vector3d(0.4, -0.3, 0.2);
  writeMessage(messages, "task_position", lcmio::toLcm(task_switch));

  // Files.
  writeTrajectoryFile(line, (out / "trajectory_file" / "straight_line.json").string());
  theta.misspecification.pushes = theta.misspecification.pushes_below = theta.misspecification.evidence_pushes = 1;
  theta.misspecification.known_sums = {{"table", {0.1, 1}}};
  theta.misspecification.candidate_sums = {{"cup", {0.7, 1}}, {"human", {0.2, 1}}};
  theta.misspecification.candidate_theta = {{"cup", 0.02}, {"human", -0.01}};
  writeText(out / "state_files" / "theta.json", thetaStateText(theta));
  const nlohmann::json planner_state = {{"plan_id", 7}, {"start_utime", 1000000}, {"trajectory", trajectoryToJson(line)},
                                        {"theta", std::vector<double>(task.features.size(), 1.0)}, {"theta_seq", 2}};
  writeText(out / "state_files" / "planner.json", planner_state.dump(1));
  nlohmann::json record = {{"run", "synthetic"}, {"participant", 1}, {"index", 0}, {"t_push", 2.5},
                           {"deform_start_index", 2}, {"known", {"table"}}, {"corrected", "coffee"},
                           {"authors", {{"dPhi", {{"table", 0.0}}}, {"beta", {{"table", 1.0}}}, {"beta_u", {{"table", 0.5}}}}}};
  nlohmann::json waypoints = nlohmann::json::array();
  for (int i = 0; i < 10; ++i) waypoints.push_back(std::vector<double>(dof, 0.1 * i));
  record["plan"] = waypoints;
  record["deformed"] = waypoints;
  record["u_h"] = std::vector<double>(dof, 0.0);
  writeText(out / "recorded_pushes" / "synthetic.json", nlohmann::json{{"pushes", {record}}}.dump(1));
  return 0;
}
