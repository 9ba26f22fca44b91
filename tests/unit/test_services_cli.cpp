#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <utility>
#include <vector>

#include "test_support.hpp"

namespace phri {
namespace {

struct ServiceRun {
  int exit_code = -1;
  std::string err;
};

ServiceRun runService(const std::string& binary, const std::string& arguments) {
  test::TempDir dir;
  const std::string err = dir.path("err");
  const int status = std::system((binary + " " + arguments + " >/dev/null 2>" + err).c_str());
  ServiceRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream f(err);
  r.err.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  return r;
}

// A bad config stops a service before it touches the network: exit 2 and one line naming the
// file and key.
TEST(ServicesCli, BadConfigsGiveOneLineNamingFileAndKey) {
  test::TempDir dir;
  const std::string arm = dir.file("arm.yaml", "robot: " + test::jacoUrdf() + "\ninitial_q: [1, 2, 3]\n");
  const std::string monitor = dir.file("monitor.yaml", "thresholds: [1, -2]\n");
  const std::string human = dir.file("human.yaml", "task: " + test::defaultTask() + "\ntheta_star: {sofa: 1}\n");
  for (const auto& [binary, config, words] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {PHRI_ARM_SIM, arm, "arm.yaml: initial_q"},
           {PHRI_TORQUE_MONITOR, monitor, "monitor.yaml: thresholds[1]: must be positive"},
           {PHRI_HUMAN_SIM, human, "feature 'sofa'"},
           {PHRI_ARM_SIM, dir.path("missing.yaml"), "missing.yaml: no such file"}}) {
    const ServiceRun r = runService(binary, "--config " + config + " --lcm-url memq://");
    EXPECT_EQ(r.exit_code, 2) << binary << ": " << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

// A bad command line is bad input like any other: exit 2 and one line naming the program and
// the option; --help exits 0. Every service and the launcher.
TEST(ServicesCli, ConfigIsRequired) {
  for (const auto& [binary, required] : std::vector<std::pair<std::string, std::string>>{
           {PHRI_ARM_SIM, "--config"}, {PHRI_TORQUE_MONITOR, "--config"}, {PHRI_HUMAN_SIM, "--config"},
           {PHRI_BETA_ESTIMATOR, "--config"}, {PHRI_THETA_LEARNER, "--config"}, {PHRI_PLANNER, "--config"},
           {PHRI_LAUNCH, "--stack"}}) {
    const ServiceRun missing = runService(binary, "");
    EXPECT_EQ(missing.exit_code, 2) << binary << ": " << missing.err;
    EXPECT_NE(missing.err.find(required), std::string::npos) << missing.err;
    EXPECT_EQ(std::count(missing.err.begin(), missing.err.end(), '\n'), 1) << missing.err;
    const ServiceRun unknown = runService(binary, "--no-such-option 1");
    EXPECT_EQ(unknown.exit_code, 2) << binary << ": " << unknown.err;
    EXPECT_EQ(runService(binary, "--help").exit_code, 0) << binary;
  }
}

// --set goes through the config's own checks: an unknown key, a bad value or no '=' stops every
// service with exit 2 and one line naming the override; the launcher's service overrides too.
TEST(ServicesCli, BadOverridesGiveOneLineNamingTheOverride) {
  const auto config = [](const std::string& name) { return " --config " + test::sourcePath("deploy/config/" + name); };
  for (const auto& [binary, file] : std::vector<std::pair<std::string, std::string>>{
           {PHRI_ARM_SIM, "arm_sim.yaml"}, {PHRI_TORQUE_MONITOR, "torque_monitor.yaml"}, {PHRI_HUMAN_SIM, "human_sim.yaml"},
           {PHRI_BETA_ESTIMATOR, "beta_estimator.yaml"}, {PHRI_THETA_LEARNER, "theta_learner.yaml"},
           {PHRI_PLANNER, "planner.yaml"}}) {
    for (const auto& [set, words] : std::vector<std::pair<std::string, std::string>>{
             {"no_such_key=1", "--set no_such_key=1: " + test::sourcePath("deploy/config/" + file) + ": no_such_key: unknown key"},
             {"channel_prefix=[a]", "--set channel_prefix=[a]: "},
             {"channel_prefix", "--set channel_prefix: expected KEY=VALUE"}}) {
      const ServiceRun r = runService(binary, config(file) + " --lcm-url memq:// --set '" + set + "'");
      EXPECT_EQ(r.exit_code, 2) << binary << ": " << r.err;
      EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    }
  }
  const ServiceRun range = runService(PHRI_TORQUE_MONITOR, config("torque_monitor.yaml") + " --set end_samples=0");
  EXPECT_EQ(range.exit_code, 2) << range.err;
  EXPECT_NE(range.err.find("--set end_samples=0: "), std::string::npos) << range.err;
  EXPECT_NE(range.err.find("end_samples: must be at least 1, got 0"), std::string::npos) << range.err;
  test::TempDir dir;  // nothing may be written there
  const std::string stack = " --stack " + test::sourcePath("deploy/config/stack_sim.yaml") + " --systemd " + dir.path("units");
  for (const auto& [set, words] : std::vector<std::pair<std::string, std::string>>{
           {"phri-nobody:seed=1", "--set phri-nobody:seed=1: the stack runs no service 'phri-nobody'"},
           {"phri-planner:state_file", "--set phri-planner:state_file: expected SERVICE:KEY=VALUE"},
           {"restart.initial_backoff=-1", "--set restart.initial_backoff=-1: "}}) {
    const ServiceRun r = runService(PHRI_LAUNCH, stack + " --set '" + set + "'");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

// The launcher hands a service's overrides to it as --set (here: into its systemd unit).
TEST(ServicesCli, LauncherPassesServiceOverridesOn) {
  test::TempDir dir;
  const ServiceRun r = runService(PHRI_LAUNCH, "--stack " + test::sourcePath("deploy/config/stack_sim.yaml") + " --systemd " +
                                                   dir.path("units") + " --set phri-planner:state_file=/tmp/p.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream unit(dir.path("units/phri-planner.service"));
  const std::string text((std::istreambuf_iterator<char>(unit)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("'--set' 'state_file=/tmp/p.json'"), std::string::npos) << text;
  std::ifstream other(dir.path("units/phri-arm-sim.service"));
  const std::string arm((std::istreambuf_iterator<char>(other)), std::istreambuf_iterator<char>());
  EXPECT_EQ(arm.find("--set"), std::string::npos) << arm;
}

// Lockstep with run_for: the simulator runs its sim seconds and exits cleanly on memq://.
TEST(ServicesCli, ArmSimRunsInLockstepAndExits) {
  const ServiceRun r = runService(PHRI_ARM_SIM, "--config " + test::sourcePath("deploy/config/arm_sim.yaml") +
                                             " --lcm-url memq:// --clock lockstep --run-for 2");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("2.000 s simulated"), std::string::npos) << r.err;
  // The same from overrides of the config's keys.
  const ServiceRun set = runService(PHRI_ARM_SIM, "--config " + test::sourcePath("deploy/config/arm_sim.yaml") +
                                                 " --lcm-url memq:// --set clock=lockstep --set run_for=1.5");
  EXPECT_EQ(set.exit_code, 0) << set.err;
  EXPECT_NE(set.err.find("1.500 s simulated"), std::string::npos) << set.err;
}

}  // namespace
}  // namespace phri
