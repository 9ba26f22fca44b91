// Every shipped config (deploy/config, a task's planner: section) read through its loader with
// the values it had before the schema, and --set on them with the same checks.
#include <gtest/gtest.h>

#include <phri/config/inference_config.hpp>
#include <phri/config/inference_service_config.hpp>
#include <phri/config/planner_options_file.hpp>
#include <phri/config/planner_service_config.hpp>
#include <phri/config/sim_config.hpp>
#include <phri/config/stack_file.hpp>

#include "test_support.hpp"

namespace phri {
namespace {

using test::errorOf;

TEST(ShippedConfigs, LoadWithTheirValuesAndPathsRelativeToTheirFile) {
  const std::string cfg = test::sourcePath("deploy/config/");
  const ArmSimServiceConfig arm = loadArmSimConfig(cfg + "arm_sim.yaml");
  EXPECT_EQ(arm.arm.physics_rate, 1000.0);
  EXPECT_EQ(arm.arm.control.watchdog_timeout, 3.0);
  EXPECT_EQ(arm.arm.control.acceleration_feedforward_window, 0.05);
  EXPECT_EQ(arm.arm.physics.gravity.z(), -9.81);
  EXPECT_EQ(arm.arm.control.gravity.z(), -9.81);
  EXPECT_EQ(arm.commander, "phri-planner");
  EXPECT_EQ(arm.arm.seed, 1u);

  const TorqueMonitorServiceConfig monitor = loadTorqueMonitorConfig(cfg + "torque_monitor.yaml");
  EXPECT_EQ(monitor.monitor.end_samples, 10);
  EXPECT_EQ(monitor.monitor.release_fraction, 0.6);

  const HumanSimServiceConfig human = loadHumanSimConfig(cfg + "human_sim.yaml");
  EXPECT_EQ(human.human.acceptable_cost, 0.3);
  EXPECT_EQ(human.human.style, PersonStyle::kCalibrated);
  EXPECT_EQ(human.people_path, test::sourcePath("deploy/config/people.yaml"));
  EXPECT_EQ(human.task.source, test::sourcePath("deploy/tasks/default.yaml"));

  const BetaEstimatorServiceConfig estimator = loadBetaEstimatorServiceConfig(cfg + "beta_estimator.yaml");
  EXPECT_EQ(estimator.known, std::vector<std::string>{"table"});
  EXPECT_EQ(estimator.task.deformation_mu, 0.01);
  EXPECT_EQ(estimator.inference.relevance_model_path, test::sourcePath("deploy/config/relevance.yaml"));
  EXPECT_EQ(estimator.inference.estimator.tolerances.max_iterations, 50);
  EXPECT_EQ(estimator.inference.learner.gains.at("laptop").alpha, 100.0);

  const ThetaLearnerServiceConfig learner = loadThetaLearnerServiceConfig(cfg + "theta_learner.yaml");
  EXPECT_EQ(learner.state_file, test::sourcePath("deploy/config/phri-theta-state.json"));
  EXPECT_EQ(learner.initial_theta.size(), 1);
  EXPECT_EQ(learner.inference.learner.relevance.switch_probability, 0.05);

  const PlannerServiceConfig planner = loadPlannerServiceConfig(cfg + "planner.yaml");
  EXPECT_EQ(planner.node.state_file, test::sourcePath("deploy/config/phri-planner-state.json"));
  EXPECT_EQ(planner.node.start_delay, 1.0);
  EXPECT_EQ(planner.node.theta[planner.task.findFeature("efficiency")], 1.0);
  EXPECT_EQ(planner.node.theta.sum(), 1.0);
  EXPECT_EQ(planner.node.planner.linear_solver, PlannerOptions().linear_solver);

  const Stack stack = loadStack(cfg + "stack_two_host.yaml");
  ASSERT_EQ(stack.services.size(), 6u);
  EXPECT_EQ(stack.services[3].config, test::sourcePath("deploy/config/beta_estimator.yaml"));
  EXPECT_EQ(stack.services[3].host, "brain");
  EXPECT_EQ(stack.restart.max_restarts, 20);
}

TEST(ShippedConfigs, SetOverridesTheirKeysWithTheSameChecks) {
  const std::string cfg = test::sourcePath("deploy/config/");
  EXPECT_EQ(loadTorqueMonitorConfig(cfg + "torque_monitor.yaml", {"end_samples=12"}).monitor.end_samples, 12);
  EXPECT_EQ(loadArmSimConfig(cfg + "arm_sim.yaml", {"safety.watchdog_timeout=6"}).arm.control.watchdog_timeout, 6.0);
  EXPECT_EQ(loadHumanSimConfig(cfg + "human_sim.yaml", {"preset=cup_relevant"}).human.theta_star.count("cup"), 1u);
  const ThetaLearnerServiceConfig learner =
      loadThetaLearnerServiceConfig(cfg + "theta_learner.yaml", {"known=[table, cup]", "initial_theta=[0.5, 0]", "method=fixed"});
  EXPECT_EQ(learner.known.size(), 2u);
  EXPECT_EQ(learner.initial_theta[0], 0.5);
  EXPECT_EQ(learner.inference.learner.method, LearningMethod::kFixed);
  EXPECT_EQ(loadStack(cfg + "stack_sim.yaml", {"restart.initial_backoff=0.2"}).restart.initial_backoff, 0.2);

  const std::string monitor = cfg + "torque_monitor.yaml";
  EXPECT_EQ(errorOf([&] { loadTorqueMonitorConfig(monitor, {"end_samples=0"}); }),
            "--set end_samples=0: " + monitor + ": end_samples: must be at least 1, got 0");
  EXPECT_EQ(errorOf([&] { loadTorqueMonitorConfig(monitor, {"monitor.end_samples=12"}); }),
            "--set monitor.end_samples=12: " + monitor + ": monitor: unknown key");
  EXPECT_EQ(errorOf([&] { loadTorqueMonitorConfig(monitor, {"bias=[1, 2]"}); }),
            "--set bias=[1, 2]: " + monitor + ": bias: expected 7 numbers (one per threshold), got 2");
  const std::string arm = cfg + "arm_sim.yaml";
  EXPECT_EQ(errorOf([&] { loadArmSimConfig(arm, {"initial_q=[1, 2]"}); }),
            "--set initial_q=[1, 2]: " + arm + ": initial_q: expected 7 numbers, got 2");
  const std::string what = errorOf([&] { loadThetaLearnerServiceConfig(cfg + "theta_learner.yaml", {"known=[table, cup]"}); });
  EXPECT_NE(what.find("initial_theta: expected 2 numbers, got 1"), std::string::npos) << what;
  const std::string planner = cfg + "planner.yaml";
  EXPECT_EQ(errorOf([&] { loadPlannerServiceConfig(planner, {"initial_theta.tabel=1"}); }),
            "--set initial_theta.tabel=1: " + planner + ": initial_theta.tabel: the task has no such feature");
}

TEST(PlannerOptionsSection, DefaultsCrossKeyRulesAndUnknownKeys) {
  test::TempDir dir;
  const PlannerOptions defaults;
  const PlannerOptions none = loadPlannerOptions(dir.file("a.yaml", "robot: x.urdf\n"));  // no section: defaults
  EXPECT_EQ(none.check_distance, defaults.check_distance);
  EXPECT_EQ(none.seed, defaults.seed);
  EXPECT_EQ(loadPlannerOptions(dir.file("b.yaml", "planner: {mode: nlp, seed: 7}\n")).mode, PlannerMode::kNlp);
  const std::string c = dir.file("c.yaml", "planner: {margin: 0.1}\n");
  EXPECT_EQ(errorOf([&] { loadPlannerOptions(c); }), c + ": planner.check_distance: must exceed margin plus margin_buffer");
  const std::string d = dir.file("d.yaml", "planner: {mode: fast}\n");
  EXPECT_EQ(errorOf([&] { loadPlannerOptions(d); }), d + ": planner.mode: unknown planner mode 'fast' (sqp, nlp)");
  const std::string e = dir.file("e.yaml", "planner: {seed: -1}\n");
  EXPECT_NE(errorOf([&] { loadPlannerOptions(e); }).find(e + ": planner.seed: must be in [0, "), std::string::npos);
  const std::string f = dir.file("f.yaml", "planner: {start_escape_segments: 0}\n");  // a way out takes a segment
  EXPECT_EQ(errorOf([&] { loadPlannerOptions(f); }), f + ": planner.start_escape_segments: must be at least 1, got 0");
  EXPECT_EQ(loadPlannerOptions(dir.file("g.yaml", "planner: {start_escape_segments: 2}\n")).start_escape_segments, 2);
  const std::string h = dir.file("h.yaml", "planner: {postcheck_threads: 0}\n");  // the caller's thread at least
  EXPECT_EQ(errorOf([&] { loadPlannerOptions(h); }), h + ": planner.postcheck_threads: must be in [1, 64], got 0");
  EXPECT_EQ(loadPlannerOptions(dir.file("i.yaml", "planner: {postcheck_threads: 1}\n")).postcheck_threads, 1);
}

}  // namespace
}  // namespace phri
