// LossyLink (phri-lcm-bridge's faults): the configured rates, bursts, delay, duplicates and
// reordering happen as configured and the same way for the same seed; EchoFilter stops a
// bridged message from crossing back.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <phri/util/lossy_link.hpp>

namespace phri {
namespace {

LossyLink::Message numbered(int i) {
  return {"CH", {static_cast<uint8_t>(i & 0xff), static_cast<uint8_t>(i >> 8), static_cast<uint8_t>(i >> 16)}};
}
int numberOf(const LossyLink::Message& m) { return m.data[0] | (m.data[1] << 8) | (m.data[2] << 16); }

/// `n` messages at 100 Hz through `link`, all read out afterwards.
std::vector<int> send(LossyLink& link, int n) {
  for (int i = 0; i < n; ++i) link.push(numbered(i), 0.01 * i);
  std::vector<int> out;
  for (const auto& m : link.due(1e9)) out.push_back(numberOf(m));
  return out;
}

TEST(LossyLink, WithoutFaultsEveryMessageArrivesInOrderAtOnce) {
  LossyLink link({}, 1, 0.0);
  link.push(numbered(7), 3.0);
  EXPECT_EQ(link.nextDue(), 3.0);
  ASSERT_EQ(link.due(3.0).size(), 1u);
  EXPECT_TRUE(std::isinf(link.nextDue()));
  LossyLink plain({}, 1, 0.0);
  const auto out = send(plain, 1000);
  ASSERT_EQ(out.size(), 1000u);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(out[i], i);
}

TEST(LossyLink, IndependentLossAtItsRateAndTheSameForTheSameSeed) {
  LinkFaults faults;
  faults.drop = 0.1;
  LossyLink a(faults, 42, 0.0), b(faults, 42, 0.0), c(faults, 43, 0.0);
  const auto out = send(a, 20000);
  EXPECT_NEAR(1.0 - out.size() / 20000.0, 0.1, 0.01);  // binomial sd ≈ 0.002
  EXPECT_EQ(a.stats().dropped, 20000 - static_cast<int64_t>(out.size()));
  EXPECT_EQ(send(b, 20000), out);  // seeded: the same messages lost
  EXPECT_NE(send(c, 20000), out);
  // Loss is independent: runs of consecutive losses are as rare as 0.1^k says.
  int pairs = 0;
  for (size_t i = 1; i < out.size(); ++i) pairs += out[i] - out[i - 1] >= 3;  // two or more lost in a row
  EXPECT_NEAR(pairs / 20000.0, 0.01 * 0.9, 0.004);
}

TEST(LossyLink, BurstsLoseEverythingForTheirDurationEveryPeriod) {
  LinkFaults faults;
  faults.burst_period = 2.0;
  faults.burst_duration = 0.2;
  LossyLink link(faults, 1, 5.0);
  EXPECT_TRUE(link.inBurst(5.0));
  EXPECT_TRUE(link.inBurst(5.199));
  EXPECT_FALSE(link.inBurst(5.2));
  EXPECT_FALSE(link.inBurst(6.99));
  EXPECT_TRUE(link.inBurst(7.1));
  EXPECT_FALSE(link.inBurst(4.0));  // before the link started
  // 10 s at 100 Hz, each message mid-way between two ticks (no ties at a burst's edges).
  for (int i = 0; i < 1000; ++i) link.push(numbered(i), 5.005 + 0.01 * i);
  EXPECT_EQ(link.stats().burst_dropped, 100);  // 5 bursts of 20 messages
  EXPECT_EQ(link.stats().dropped, 0);
  for (const auto& m : link.due(1e9)) EXPECT_FALSE(link.inBurst(5.005 + 0.01 * numberOf(m)));
}

TEST(LossyLink, DelayDuplicatesAndReordering) {
  LinkFaults faults;
  faults.delay = 0.1;
  LossyLink delayed(faults, 1, 0.0);
  delayed.push(numbered(1), 1.0);
  EXPECT_TRUE(delayed.due(1.09).empty());
  EXPECT_EQ(delayed.due(1.1).size(), 1u);

  faults = {};
  faults.duplicate = 0.2;
  LossyLink doubled(faults, 3, 0.0);
  const auto out = send(doubled, 10000);
  EXPECT_NEAR(out.size() / 10000.0 - 1.0, 0.2, 0.02);
  EXPECT_EQ(static_cast<int64_t>(out.size()), 10000 + doubled.stats().duplicated);
  for (size_t i = 1; i < out.size(); ++i) EXPECT_LE(out[i - 1], out[i]);  // a copy right after its original

  faults = {};
  faults.reorder = 0.2;
  faults.reorder_delay = 0.05;  // 5 messages at 100 Hz
  LossyLink shuffled(faults, 5, 0.0);
  const auto mixed = send(shuffled, 10000);
  ASSERT_EQ(mixed.size(), 10000u);  // nothing lost
  int overtaken = 0;
  for (size_t i = 1; i < mixed.size(); ++i) overtaken += mixed[i] < mixed[i - 1];
  EXPECT_GT(overtaken, 1000);
  EXPECT_NEAR(shuffled.stats().reordered / 10000.0, 0.2, 0.02);
  std::vector<int> sorted = mixed;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 10000; ++i) ASSERT_EQ(sorted[i], i);
}

TEST(EchoFilter, ABridgedMessageDoesNotCrossBack) {
  EchoFilter echoes(2.0);
  const std::vector<uint8_t> bytes{1, 2, 3};
  echoes.sent("THETA", bytes, 10.0);
  echoes.sent("THETA", bytes, 10.0);  // a duplicate: two copies come back
  EXPECT_FALSE(echoes.isEcho("ARM_STATUS", bytes, 10.001));
  EXPECT_FALSE(echoes.isEcho("THETA", {1, 2}, 10.001));
  EXPECT_TRUE(echoes.isEcho("THETA", bytes, 10.001));
  EXPECT_TRUE(echoes.isEcho("THETA", bytes, 10.002));
  EXPECT_FALSE(echoes.isEcho("THETA", bytes, 10.003));  // a third one is someone else's
  echoes.sent("THETA", bytes, 10.0);
  EXPECT_FALSE(echoes.isEcho("THETA", bytes, 13.0));  // forgotten after its ttl
  EXPECT_EQ(echoes.pending(), 0u);
}

}  // namespace
}  // namespace phri
