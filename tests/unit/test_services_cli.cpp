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

// Lockstep with run_for: the simulator runs its sim seconds and exits cleanly on memq://.
TEST(ServicesCli, ArmSimRunsInLockstepAndExits) {
  const ServiceRun r = runService(PHRI_ARM_SIM, "--config " + test::sourcePath("deploy/config/arm_sim.yaml") +
                                             " --lcm-url memq:// --clock lockstep --run-for 2");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("2.000 s simulated"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace phri
