// phri-viz as a process: exit 2 and one line naming the file and key for a bad config (a bind
// address that is not an address, a page rate above 30 Hz, an unknown CPU priority, no built
// page); 1 and one line when its port is taken; 0 on SIGTERM; its threads at idle CPU priority.
#include <gtest/gtest.h>

#include <algorithm>

#include "service_run.hpp"
#include "test_support.hpp"

namespace phri {
namespace {

const std::string kConfig = " --config " + test::sourcePath("deploy/config/viz.yaml") + " --lcm-url memq://";

void expectOneLine(const test::ServiceRun& r, int exit_code, const std::string& words) {
  EXPECT_EQ(r.exit_code, exit_code) << r.err;
  EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(VizService, BadConfigExits2WithOneLine) {
  expectOneLine(test::runService(PHRI_VIZ, kConfig + " --set bind_address=localhost"), 2,
                "viz.yaml: bind_address: 'localhost' is not an IPv4 or IPv6 address");
  expectOneLine(test::runService(PHRI_VIZ, kConfig + " --set arm_status_hz=60"), 2, "viz.yaml: arm_status_hz");
  expectOneLine(test::runService(PHRI_VIZ, kConfig + " --set port=70000"), 2, "viz.yaml: port");
  expectOneLine(test::runService(PHRI_VIZ, kConfig + " --set cpu_priority=high"), 2, "viz.yaml: cpu_priority");
  test::TempDir empty;
  expectOneLine(test::runService(PHRI_VIZ, kConfig + " --set port=0 --set web_root=" + empty.path("")), 2, "no index.html");
}

TEST(VizService, StopsWith0OnSigtermAnd1WhenItsPortIsTaken) {
  const test::ServiceRun stop = test::runInDir(std::string(PHRI_VIZ) + kConfig + " --set port=0", "kill -TERM $pid");
  EXPECT_EQ(stop.exit_code, 0) << stop.err;
  EXPECT_NE(stop.err.find("page at http://127.0.0.1:"), std::string::npos) << stop.err;
  // A second phri-viz on the first one's port.
  test::TempDir dir;
  const std::string second = dir.path("second");
  const test::ServiceRun first = test::runInDir(
      std::string(PHRI_VIZ) + kConfig + " --set port=0",
      "port=$(grep -o '127.0.0.1:[0-9]*' err | head -1 | cut -d: -f2); " + std::string(PHRI_VIZ) + kConfig +
          " --set port=$port 2>" + second + "; echo \"exit $?\" >>" + second + "; kill -TERM $pid");
  EXPECT_EQ(first.exit_code, 0) << first.err;
  const std::string err = test::readFile(second);
  EXPECT_NE(err.find("cannot listen on 127.0.0.1:"), std::string::npos) << err;
  EXPECT_NE(err.find("exit 1\n"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 2) << err;  // one line, and the exit code
}

/// The scheduling policy of every thread of a phri-viz started with `settings`, once it serves.
std::string threadPolicies(const std::string& settings) {
  test::TempDir dir;
  const std::string out = dir.path("policies");
  const test::ServiceRun run = test::runInDir(
      std::string(PHRI_VIZ) + kConfig + " --set port=0 " + settings,
      "for i in $(seq 100); do grep -q 'page at' err && break; sleep 0.05; done; "
      "for t in /proc/$pid/task/*; do chrt -p ${t##*/} | head -1 | sed 's/.*: //'; done >" + out + "; kill -TERM $pid");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return test::readFile(out);
}

// The viewer is off the control loop: on a machine it shares with the services it takes only
// CPU time they leave (SCHED_IDLE), every thread of it, the server's included.
TEST(VizService, EveryThreadRunsAtIdleCpuPriorityUnlessConfiguredNormal) {
  const std::string idle = threadPolicies("");
  EXPECT_GE(std::count(idle.begin(), idle.end(), '\n'), 2) << idle;  // the LCM loop and the server's thread(s)
  EXPECT_EQ(idle.find("SCHED_OTHER"), std::string::npos) << idle;
  EXPECT_NE(idle.find("SCHED_IDLE"), std::string::npos) << idle;
  const std::string normal = threadPolicies("--set cpu_priority=normal");
  EXPECT_EQ(normal.find("SCHED_IDLE"), std::string::npos) << normal;
  EXPECT_NE(normal.find("SCHED_OTHER"), std::string::npos) << normal;
}

}  // namespace
}  // namespace phri
