#include <gtest/gtest.h>

#include <phri/viz/client_queue.hpp>
#include <phri/viz/rate_gate.hpp>

namespace phri::viz {
namespace {

using namespace std::chrono_literals;

TEST(VizRateGate, OpensAtMostOncePerPeriod) {
  RateGate gate(30.0);
  const auto t0 = RateGate::Clock::time_point{} + 1h;
  int opened = 0;
  for (int ms = 0; ms < 1000; ++ms) opened += gate.open(t0 + std::chrono::milliseconds(ms));  // 1 kHz offers
  EXPECT_EQ(opened, 30);  // at 0, 34, 67, ... ms: ≤ 30 Hz
  EXPECT_TRUE(gate.open(t0 + 2s));
  EXPECT_FALSE(gate.open(t0 + 2s + 30ms));
}

TEST(VizRateGate, RefusesRatesOutOfRange) {
  EXPECT_THROW(RateGate(0.0), InputError);
  EXPECT_THROW(RateGate(-1.0), InputError);
}

TEST(VizClientQueue, DropsTheOldestWhenFull) {
  ClientQueue queue(3);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(queue.push(std::make_shared<const std::string>(std::to_string(i))), i >= 3);
  EXPECT_EQ(queue.size(), 3u);
  EXPECT_EQ(queue.dropped(), 2);
  EXPECT_EQ(*queue.pop(), "2");
  EXPECT_EQ(*queue.pop(), "3");
  EXPECT_EQ(*queue.pop(), "4");
  EXPECT_EQ(queue.pop(), nullptr);
  EXPECT_THROW(ClientQueue(0), InputError);
}

}  // namespace
}  // namespace phri::viz
