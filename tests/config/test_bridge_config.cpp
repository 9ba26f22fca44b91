// phri-lcm-bridge's config: the shipped file is a plain relay, --set reaches each direction's
// faults, and impossible faults are refused naming the key.
#include <gtest/gtest.h>

#include <phri/config/bridge_config.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

using test::errorOf;

TEST(BridgeConfig, ShippedIsAPlainRelayAndSetReachesEachDirection) {
  const std::string path = test::sourcePath("deploy/config/lcm_bridge.yaml");
  const BridgeServiceConfig plain = loadBridgeServiceConfig(path);
  EXPECT_NE(plain.local_url, plain.remote_url);
  EXPECT_EQ(plain.to_remote.channels, std::vector<std::string>{".*"});
  EXPECT_EQ(plain.to_remote.faults.drop, 0.0);
  EXPECT_EQ(plain.to_local.faults.duplicate, 0.0);
  const BridgeServiceConfig lossy =
      loadBridgeServiceConfig(path, {"to_remote.drop=0.1", "to_local.burst_period=2", "to_local.burst_duration=0.2",
                                     "to_local.channels=[TRAJECTORY, THETA]", "seed=7"});
  EXPECT_EQ(lossy.to_remote.faults.drop, 0.1);
  EXPECT_EQ(lossy.to_local.faults.drop, 0.0);
  EXPECT_EQ(lossy.to_local.faults.burst_period, 2.0);
  EXPECT_EQ(lossy.to_local.channels, (std::vector<std::string>{"TRAJECTORY", "THETA"}));
  EXPECT_EQ(lossy.seed, 7u);
}

TEST(BridgeConfig, ImpossibleFaultsAreRefusedByName) {
  const std::string path = test::sourcePath("deploy/config/lcm_bridge.yaml");
  EXPECT_EQ(errorOf([&] { loadBridgeServiceConfig(path, {"to_remote.drop=1.5"}); }),
            "--set to_remote.drop=1.5: " + path + ": to_remote.drop: must be in [0, 1], got 1.5");
  const std::string burst = errorOf([&] {
    loadBridgeServiceConfig(path, {"to_local.burst_period=1", "to_local.burst_duration=1"});
  });
  EXPECT_NE(burst.find("to_local.burst_duration: must be shorter than burst_period"), std::string::npos) << burst;
  EXPECT_NE(errorOf([&] { loadBridgeServiceConfig(path, {"to_local.delay=-1"}); }).find("to_local.delay"), std::string::npos);
  EXPECT_NE(errorOf([&] { loadBridgeServiceConfig(path, {"to_local.loss=0.1"}); }).find("unknown key"), std::string::npos);
  const std::string regex = errorOf([&] { loadBridgeServiceConfig(path, {"to_remote.log_lost=[\"THETA(\"]"}); });
  EXPECT_NE(regex.find("to_remote.log_lost: 'THETA(' is not a regular expression"), std::string::npos) << regex;
}

}  // namespace
}  // namespace phri
