#include <phri/config/planner_options_file.hpp>
#include <phri/experiment/experiment_setup.hpp>

#include <filesystem>

#include <phri/planning/planner_options.hpp>
#include <phri/util/error.hpp>

namespace phri {

HumanSimServiceConfig ExperimentSetup::preset(const std::string& name) const {
  return loadHumanSimConfig(human_config_path, {"preset=" + name});
}

int ExperimentSetup::featureIndex(const std::string& name, const std::string& where) const {
  const int index = task.findFeature(name);
  if (index < 0) throw InputError(where, "task " + task_path + " has no feature '" + name + "'");
  return index;
}

ExperimentSetup loadExperimentSetup(const std::string& config_dir, const std::string& task_path,
                                    const std::string& relevance_path) {
  const auto file = [&](const std::string& name) {
    const std::string path = (std::filesystem::path(config_dir) / name).string();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw InputError(path, "not found (expected in the config directory)");
    return path;
  };
  ExperimentSetup s;
  s.task_path = task_path;
  s.task = loadTask(task_path);
  const ArmSimServiceConfig arm = loadArmSimConfig(file("arm_sim.yaml"));
  if (arm.robot->dof() != s.task.robot->dof()) throw InputError(task_path, "robot differs from arm_sim.yaml's");
  s.arm = arm.arm;
  s.arm.initial_q = s.task.start;  // the services' demo does the same (run-system.sh)
  s.monitor = loadTorqueMonitorConfig(file("torque_monitor.yaml")).monitor;
  s.human_config_path = file("human_sim.yaml");
  s.human = loadHumanSimConfig(s.human_config_path).human;
  const BetaEstimatorServiceConfig estimator = loadBetaEstimatorServiceConfig(file("beta_estimator.yaml"));
  s.deformation_mu = estimator.task.deformation_mu;
  // A calibrated person takes steepest descent through the deformation the estimator uses.
  s.human.deformation_mu = s.deformation_mu;
  s.human.deformation_window = s.task.deformation_window;
  s.remembered_plans = estimator.remembered_plans;
  s.inference = estimator.inference;
  if (!relevance_path.empty()) s.inference.relevance = RelevanceModel::load(relevance_path);
  const ThetaLearnerServiceConfig learner = loadThetaLearnerServiceConfig(file("theta_learner.yaml"));
  for (size_t i = 0; i < learner.known.size(); ++i) s.learner_initial_theta[learner.known[i]] = learner.initial_theta[i];
  const PlannerServiceConfig planner = loadPlannerServiceConfig(file("planner.yaml"));
  s.planner = planner.node;
  s.planner.planner = loadPlannerOptions(task_path);
  s.planner.state_file.clear();
  s.planner.theta = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s.task.features.size()));
  // planner.yaml's weights are by feature name; carry them over to this task's order.
  for (size_t i = 0; i < planner.task.features.size(); ++i) {
    const int j = s.task.findFeature(planner.task.features[i]->name());
    if (j >= 0) s.planner.theta[j] = planner.node.theta[i];
  }
  return s;
}

}  // namespace phri
