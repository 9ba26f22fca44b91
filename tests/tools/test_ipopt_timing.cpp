// tools/runtime/ipopt_timing.cpp: Ipopt's task timing in phri's own executables.
#include <gtest/gtest.h>

#include <coin/IpUtils.hpp>

#include <chrono>
#include <thread>
#include <utility>

#include <phri/planning/ipopt_solver.hpp>

namespace phri {
namespace {

// In phri's own executables (this test links phri_runtime) Ipopt's task timing is replaced: off,
// CpuTime is a wall clock and SysTime 0; on, both are the process's CPU times again.
TEST(IpoptTiming, PhrisExecutablesReplaceIpoptsCpuTime) {
  const auto whileSleeping = [] {
    const double cpu = Ipopt::CpuTime(), sys = Ipopt::SysTime();
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    return std::make_pair(Ipopt::CpuTime() - cpu, Ipopt::SysTime() - sys);
  };
  ASSERT_FALSE(ipoptTimingStatistics());
  const auto [wall, sys_off] = whileSleeping();
  EXPECT_GT(wall, 0.18);
  EXPECT_EQ(sys_off, 0.0);
  setIpoptTimingStatistics(true);
  const auto [cpu, sys_on] = whileSleeping();
  setIpoptTimingStatistics(false);
  EXPECT_LT(cpu, 0.1);
  EXPECT_LT(sys_on, 0.1);
}

}  // namespace
}  // namespace phri
