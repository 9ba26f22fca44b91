// The six service executables and phri-launch, run as processes: exit code 0 for a stop, 1 for a
// runtime failure, 2 and one line naming the input for a bad config or command line.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <utility>
#include <vector>

#include "service_run.hpp"
#include "test_support.hpp"

namespace phri {
namespace {

using test::runInDir;
using test::runService;
using test::ServiceRun;

void expectOneLine(const ServiceRun& r, int exit_code, const std::string& words, const std::string& context) {
  EXPECT_EQ(r.exit_code, exit_code) << context << ": " << r.err;
  EXPECT_NE(r.err.find(words), std::string::npos) << context << ": " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << context << ": " << r.err;
}

/// Each service with its shipped config.
const std::vector<std::pair<std::string, std::string>> kServices = {
    {PHRI_ARM_SIM, "arm_sim.yaml"},           {PHRI_TORQUE_MONITOR, "torque_monitor.yaml"},
    {PHRI_HUMAN_SIM, "human_sim.yaml"},       {PHRI_BETA_ESTIMATOR, "beta_estimator.yaml"},
    {PHRI_THETA_LEARNER, "theta_learner.yaml"}, {PHRI_PLANNER, "planner.yaml"}};

std::string shippedConfig(const std::string& file) { return test::sourcePath("deploy/config/" + file); }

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
           {PHRI_HUMAN_SIM, human, "feature 'sofa'"}}) {
    const ServiceRun r = runService(binary, "--config " + config + " --lcm-url memq://");
    EXPECT_EQ(r.exit_code, 2) << binary << ": " << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

// A config file that is not there, or not YAML, is bad input for every service and for the
// launcher's stack file: exit 2 and one line naming the file.
TEST(ServicesCli, MissingOrMalformedConfigFilesExit2NamingTheFile) {
  test::TempDir dir;
  const std::string missing = dir.path("missing.yaml"), malformed = dir.file("malformed.yaml", "robot: [\n");
  std::vector<std::pair<std::string, std::string>> runs;
  for (const auto& service : kServices) runs.push_back({service.first, "--lcm-url memq:// --config "});
  runs.push_back({PHRI_LAUNCH, "--stack "});
  for (const auto& [binary, option] : runs) {
    expectOneLine(runService(binary, option + missing), 2, "missing.yaml: no such file", binary);
    expectOneLine(runService(binary, option + malformed), 2, "malformed.yaml: malformed YAML", binary);
  }
}

// 1 for a runtime failure: LCM cannot be opened (LCM itself adds a line of its own).
TEST(ServicesCli, LcmThatCannotBeOpenedExits1) {
  for (const auto& [binary, config] : kServices) {
    const ServiceRun r = runService(binary, "--config " + shippedConfig(config) + " --lcm-url nosuch://");
    EXPECT_EQ(r.exit_code, 1) << binary << ": " << r.err;
    EXPECT_NE(r.err.find("nosuch://: cannot open LCM"), std::string::npos) << binary << ": " << r.err;
  }
}

// phri-lcm-bridge: the same exit codes. (Never run here on two real URLs: outside a test's
// network namespace only memq:// is safe, and the bridge needs two different buses.)
TEST(ServicesCli, TheBridgeExitsLikeTheServices) {
  const std::string config = "--config " + shippedConfig("lcm_bridge.yaml");
  expectOneLine(runService(PHRI_LCM_BRIDGE, config + " --lcm-url memq:// --remote-url memq://"), 2,
                "are the same bus (memq://): nothing to bridge", "same URL");
  expectOneLine(runService(PHRI_LCM_BRIDGE, config + " --lcm-url memq:// --remote-url memq:// --set to_local.reorder=2"), 2,
                "lcm_bridge.yaml: to_local.reorder: must be in [0, 1], got 2", "bad fault");
  const ServiceRun r = runService(PHRI_LCM_BRIDGE, config + " --lcm-url memq:// --remote-url nosuch://");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("nosuch://: cannot open LCM"), std::string::npos) << r.err;
  expectOneLine(runService(PHRI_LCM_BRIDGE, "--lcm-url memq://"), 2, "--config is required", "no config");
}

// 0 for a normal stop: SIGTERM once running.
TEST(ServicesCli, SigtermStopsEveryServiceWithExitCode0) {
  for (const auto& [binary, config] : kServices) {
    const ServiceRun r = runInDir(binary + " --config " + shippedConfig(config) + " --lcm-url memq://", "kill -TERM $pid");
    EXPECT_EQ(r.exit_code, 0) << binary << ": " << r.err;
  }
}

// The launcher: 0 when it stops its services as asked; 1 when it had to give one up (here
// one whose config is missing: that service exits 2, and is not restarted beyond max_restarts).
TEST(ServicesCli, LauncherExits0OnAStopAnd1WhenItGaveAServiceUp) {
  test::TempDir dir;
  const auto stack = [&](const std::string& name, const std::string& config) {
    return dir.file(name, "lcm_url: memq://\nrestart: {initial_backoff: 0.1, max_backoff: 0.1, max_restarts: 0, stop_grace: 5}\n"
                          "services:\n  - {exec: phri-theta-learner, config: " + config + "}\n");
  };
  const ServiceRun stopped = runInDir(std::string(PHRI_LAUNCH) + " --run-for 1 --stack " +
                                      stack("good.yaml", shippedConfig("theta_learner.yaml")));
  EXPECT_EQ(stopped.exit_code, 0) << stopped.err;
  EXPECT_NE(stopped.err.find("stopped phri-theta-learner"), std::string::npos) << stopped.err;
  const ServiceRun gave_up = runInDir(std::string(PHRI_LAUNCH) + " --run-for 1 --stack " +
                                      stack("bad.yaml", dir.path("missing.yaml")));
  EXPECT_EQ(gave_up.exit_code, 1) << gave_up.err;
  EXPECT_NE(gave_up.err.find("giving up"), std::string::npos) << gave_up.err;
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

}  // namespace
}  // namespace phri
