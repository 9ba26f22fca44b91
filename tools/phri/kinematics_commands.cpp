// phri fk, phri features, phri line.
#include <iostream>
#include <nlohmann/json.hpp>

#include <phri/formats/trajectory_file.hpp>
#include <phri/robot/forward_kinematics.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/error.hpp>
#include "commands.hpp"

namespace phri::cli {
namespace {

nlohmann::json poseJson(const Eigen::Isometry3d& pose) {
  nlohmann::json rotation = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rotation.push_back({pose.linear()(r, 0), pose.linear()(r, 1), pose.linear()(r, 2)});
  const Eigen::Vector3d p = pose.translation();
  return {{"position", {p.x(), p.y(), p.z()}}, {"rotation", rotation}};
}

}  // namespace

void addFkCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("fk", "world pose of every link (or one) at a configuration");
  auto robot_path = std::make_shared<std::string>();
  auto q_text = std::make_shared<std::string>();
  auto link_name = std::make_shared<std::string>();
  cmd->add_option("--robot", *robot_path, "URDF file")->required();
  cmd->add_option("--q", *q_text, "joint values q1,...,qn in chain order, rad (m)")->required();
  cmd->add_option("--link", *link_name, "only this link");
  cmd->callback([=] {
    const RobotModel robot = RobotModel::fromUrdfFile(*robot_path);
    const Eigen::VectorXd q = parseNumberList(*q_text, "--q");
    checkConfiguration(q, robot, "--q");
    ForwardKinematics fk(robot);
    fk.update(q);
    nlohmann::json links = nlohmann::json::object();
    if (!link_name->empty()) {
      const int index = robot.findLink(*link_name);
      if (index < 0) throw InputError("--link", "robot '" + robot.name() + "' has no link '" + *link_name + "'");
      links[*link_name] = poseJson(fk.linkPose(index));
    } else {
      for (int l = 0; l < robot.numLinks(); ++l) links[robot.link(l).name] = poseJson(fk.linkPose(l));
    }
    std::cout << nlohmann::json{{"links", links}}.dump(2) << "\n";
  });
}

void addFeaturesCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("features", "Φ(ξ) of a trajectory for every feature of a task");
  auto task_path = std::make_shared<std::string>();
  auto trajectory_path = std::make_shared<std::string>();
  cmd->add_option("--task", *task_path, "task YAML")->required();
  cmd->add_option("--trajectory", *trajectory_path, "trajectory JSON")->required();
  cmd->callback([=] {
    const Task task = loadTask(*task_path);
    const Trajectory trajectory = readTrajectoryFile(*trajectory_path);
    if (trajectory.dof() != task.robot->dof()) {
      throw InputError(*trajectory_path, "waypoints have " + std::to_string(trajectory.dof()) +
                                             " joints; the task's robot has " + std::to_string(task.robot->dof()));
    }
    FeatureSet features = task.featureSet();
    const Eigen::VectorXd values = features.evaluate(trajectory.waypoints);
    nlohmann::json out = nlohmann::json::object();
    for (int i = 0; i < features.size(); ++i) out[features.feature(i).name()] = values[i];
    std::cout << nlohmann::json{{"features", out}}.dump(2) << "\n";
  });
}

void addLineCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("line", "the task's straight joint-space line from start to goal, as a trajectory file");
  auto task_path = std::make_shared<std::string>();
  auto out_path = std::make_shared<std::string>();
  cmd->add_option("--task", *task_path, "task YAML")->required();
  cmd->add_option("--out", *out_path, "trajectory JSON to write (default: stdout)");
  cmd->callback([=] {
    const Trajectory line = loadTask(*task_path).straightLine();
    if (out_path->empty()) {
      std::cout << trajectoryToJson(line).dump(1) << "\n";
    } else {
      writeTrajectoryFile(line, *out_path);
    }
  });
}

}  // namespace phri::cli
