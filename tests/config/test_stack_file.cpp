// Stack files: the shipped stacks load, bad ones are named.
#include <gtest/gtest.h>

#include <phri/config/stack_file.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

TEST(StackFile, ShippedStacksLoadAndBadOnesAreNamed) {
  const Stack sim = loadStack(test::sourcePath("deploy/config/stack_sim.yaml"));
  EXPECT_EQ(sim.services.size(), 6u);
  EXPECT_EQ(sim.lcm_url, "udpm://239.255.76.67:7667?ttl=0");
  const Stack two = loadStack(test::sourcePath("deploy/config/stack_two_host.yaml"));
  EXPECT_EQ(two.services.front().host, "robot");
  test::TempDir dir;
  EXPECT_THROW(loadStack(dir.file("a.yaml", "services: [{exec: /bin/rm, config: x.yaml}]\n")), InputError);
  EXPECT_THROW(loadStack(dir.file("b.yaml", "lcm_url: x\n")), InputError);
  EXPECT_THROW(loadStack(dir.file("c.yaml", "restart: {initial_backoff: -1}\nservices: []\n")), InputError);
}

}  // namespace
}  // namespace phri
