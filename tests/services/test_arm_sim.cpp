// The arm simulator service (phri-arm-sim) as a process.
#include <gtest/gtest.h>

#include <string>

#include "service_run.hpp"
#include "test_support.hpp"

namespace phri {
namespace {

using test::runService;
using test::ServiceRun;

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
