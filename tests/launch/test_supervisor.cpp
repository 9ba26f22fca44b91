// The supervisor behind phri-launch, with ordinary programs as services (no network).
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>

#include <phri/launch/supervisor.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

TEST(Supervisor, BackoffDoublesUpToItsCap) {
  RestartPolicy policy;
  policy.initial_backoff = 0.5;
  policy.max_backoff = 3.0;
  EXPECT_DOUBLE_EQ(restartDelay(policy, 0), 0.5);
  EXPECT_DOUBLE_EQ(restartDelay(policy, 1), 1.0);
  EXPECT_DOUBLE_EQ(restartDelay(policy, 2), 2.0);
  EXPECT_DOUBLE_EQ(restartDelay(policy, 3), 3.0);
  EXPECT_DOUBLE_EQ(restartDelay(policy, 30), 3.0);
}

TEST(Supervisor, RestartsACrashingServiceThenGivesUp) {
  RestartPolicy policy;
  policy.initial_backoff = 0.02;
  policy.max_backoff = 0.05;
  policy.max_restarts = 3;
  std::vector<std::string> log;
  Supervisor supervisor({{"crasher", "/bin/sh", {"-c", "exit 3"}}}, policy, [&](const std::string& l) { log.push_back(l); });
  EXPECT_EQ(supervisor.run([] { return false; }, 2.0), 1);
  EXPECT_EQ(supervisor.restarts(0), 3);
  EXPECT_NE(log.back().find("giving up"), std::string::npos) << log.back();
}

TEST(Supervisor, StopsLongRunningServicesCleanlyAndKillsOnesThatIgnoreSigterm) {
  RestartPolicy policy;
  policy.stop_grace = 0.5;
  std::vector<std::string> log;
  Supervisor supervisor({{"sleeper", "/bin/sleep", {"30"}},
                         {"stubborn", "/bin/sh", {"-c", "trap '' TERM; while :; do sleep 0.1; done"}}},
                        policy, [&](const std::string& l) { log.push_back(l); });
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(supervisor.run([] { return false; }, 0.3), 0);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(took, 5.0);
  EXPECT_EQ(supervisor.restarts(0), 0);
  bool stopped = false, killed = false;
  for (const auto& l : log) {
    stopped |= l == "stopped sleeper";
    killed |= l.find("stubborn ignored SIGTERM") != std::string::npos;
  }
  EXPECT_TRUE(stopped);
  EXPECT_TRUE(killed);
}

}  // namespace
}  // namespace phri
