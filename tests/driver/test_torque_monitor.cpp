#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include <phri/driver/torque_monitor.hpp>
#include <phri/util/error.hpp>
#include "test_support.hpp"

namespace phri {
namespace {

// The sim's default sensor noise (deploy/config/arm_sim.yaml) and a fixed bias.
const Eigen::VectorXd kNoise = (Eigen::VectorXd(7) << 0.5, 0.5, 0.4, 0.4, 0.2, 0.2, 0.2).finished();
const Eigen::VectorXd kBias = (Eigen::VectorXd(7) << 0.8, -1.2, 0.3, 0.5, -0.2, 0.1, 0.05).finished();

// A synthetic ARM_STATUS stream at 100 Hz: still while idle, then tracking plan 3.
class Stream {
 public:
  explicit Stream(uint64_t seed, Eigen::VectorXd noise = kNoise) : rng_(seed), noise_(std::move(noise)) {}
  ArmStatus next(const Eigen::VectorXd& push, bool tracking = true) {
    ArmStatus s;
    s.utime = 1'000'000 + 10'000 * n_;
    s.seq = n_++;
    s.q = Eigen::VectorXd::Constant(7, 1.0);
    s.dq = Eigen::VectorXd::Zero(7);
    s.tau_external = kBias + push;
    for (int j = 0; j < 7; ++j) s.tau_external[j] += noise_[j] * normal_(rng_);
    s.mode = tracking ? ArmMode::kTracking : ArmMode::kIdle;
    s.plan_id = tracking ? 3 : -1;
    s.trajectory_time = tracking ? 0.01 * static_cast<double>(n_) : -1.0;
    return s;
  }

 private:
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::VectorXd noise_;
  int n_ = 0;
};

const Eigen::VectorXd kZero = Eigen::VectorXd::Zero(7);

TEST(TorqueMonitor, TenThousandSamplesOfSensorNoiseGiveNoInteraction) {
  TorqueMonitor monitor(7, {});  // bias measured at start
  Stream stream(11);
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(monitor.process(stream.next(kZero, false)).event);
  ASSERT_TRUE(monitor.biasReady());
  EXPECT_LT((monitor.bias() - kBias).cwiseAbs().maxCoeff(), 0.3);
  int events = 0;
  for (int i = 0; i < 10000; ++i) events += monitor.process(stream.next(kZero)).event.has_value();
  EXPECT_EQ(events, 0);
}

TEST(TorqueMonitor, NoiseAtThresholdLevelDoesTrigger) {
  // The same check can fail: with noise at a third of the thresholds, pushes are "seen".
  TorqueMonitorConfig config;
  config.bias = kBias;
  TorqueMonitor monitor(7, config);
  Stream stream(11, config.thresholds / 3.0);
  int events = 0;
  for (int i = 0; i < 10000; ++i) events += monitor.process(stream.next(kZero)).event.has_value();
  EXPECT_GT(events, 0);
}

TEST(TorqueMonitor, APushIsDetectedOnItsFirstSampleAboveThreshold) {
  TorqueMonitorConfig config;
  config.bias = kBias;
  TorqueMonitor monitor(7, config);
  Stream stream(12);
  std::vector<ArmStatus> samples;
  for (int i = 0; i < 300; ++i) {
    // A one-second smooth push on joint 2 peaking at 9 N·m, from sample 100.
    Eigen::VectorXd push = kZero;
    if (i >= 100 && i < 200) push[1] = 9.0 * std::pow(std::sin(M_PI * (i - 100) / 100.0), 2);
    samples.push_back(stream.next(push));
  }
  int first_above = -1;
  for (int i = 0; i < 300 && first_above < 0; ++i) {
    const Eigen::ArrayXd ratio = (samples[i].tau_external - kBias).cwiseAbs().array() / config.thresholds.array();
    if ((ratio > 1.0).any()) first_above = i;
  }
  ASSERT_GT(first_above, 100);
  std::vector<std::pair<int, InteractionEvent>> events;
  for (int i = 0; i < 300; ++i) {
    if (auto e = monitor.process(samples[i]).event) events.emplace_back(i, *e);
  }
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.front().first, first_above);
  EXPECT_EQ(events.front().second.phase, InteractionEvent::Phase::kStart);
  EXPECT_EQ(events.front().second.plan_id, 3);
  EXPECT_NEAR(events.front().second.trajectory_time, samples[first_above].trajectory_time, 1e-12);
  EXPECT_NEAR(events.front().second.u_h[1], samples[first_above].tau_external[1] - kBias[1], 1e-12);
  // One push, one event sequence: start, ongoing..., end.
  EXPECT_EQ(events.back().second.phase, InteractionEvent::Phase::kEnd);
  for (size_t k = 1; k + 1 < events.size(); ++k) {
    EXPECT_EQ(events[k].second.phase, InteractionEvent::Phase::kOngoing);
    EXPECT_EQ(events[k].first, events[k - 1].first + 1);
  }
  for (const auto& e : events) EXPECT_EQ(e.second.seq, events.front().second.seq);
  EXPECT_LT(events.back().first, 220);
}

TEST(TorqueMonitor, IgnoresPushesWhenNoTrajectoryRuns) {
  TorqueMonitorConfig config;
  config.bias = kBias;
  TorqueMonitor monitor(7, config);
  Stream stream(13);
  Eigen::VectorXd push = kZero;
  push[0] = 20.0;
  for (int i = 0; i < 50; ++i) EXPECT_FALSE(monitor.process(stream.next(push, false)).event);
  // Tracking a plan that has not started yet (negative trajectory time) is not executing either.
  ArmStatus waiting = stream.next(push);
  waiting.trajectory_time = -0.5;
  EXPECT_FALSE(monitor.process(waiting).event);
  // A push in progress ends when the trajectory stops.
  ASSERT_TRUE(monitor.process(stream.next(push)).event.has_value());
  const auto end = monitor.process(stream.next(push, false)).event;
  ASSERT_TRUE(end.has_value());
  EXPECT_EQ(end->phase, InteractionEvent::Phase::kEnd);
}

TEST(TorqueMonitor, DropsBadSamplesWithAReasonAndKeepsItsState) {
  TorqueMonitorConfig config;
  config.bias = kBias;
  Stream a(14), b(14);
  TorqueMonitor clean(7, config), dirty(7, config);
  for (int i = 0; i < 200; ++i) {
    Eigen::VectorXd push = kZero;
    if (i >= 50 && i < 120) push[4] = 3.0;
    const ArmStatus s = a.next(push);
    const ArmStatus same = b.next(push);
    const auto expected = clean.process(s).event;
    // Before every good sample, the dirty monitor sees a broken copy of it.
    ArmStatus broken = same;
    switch (i % 4) {
      case 0: broken.tau_external[2] = std::numeric_limits<double>::quiet_NaN(); break;
      case 1: broken.q.conservativeResize(6); break;
      case 2: broken.dq[0] = std::numeric_limits<double>::infinity(); break;
      case 3: broken.tau_external = Eigen::VectorXd::Constant(8, 100.0); break;
    }
    const auto r = dirty.process(broken);
    ASSERT_TRUE(r.dropped.has_value());
    EXPECT_FALSE(r.event.has_value());
    EXPECT_EQ(r.dropped->find('\n'), std::string::npos);
    const auto got = dirty.process(same);
    ASSERT_EQ(got.event.has_value(), expected.has_value()) << i;
    if (expected) EXPECT_EQ(got.event->phase, expected->phase);
    // A replayed (stale) sample is dropped too.
    EXPECT_NE(dirty.process(same).dropped.value_or("").find("not after"), std::string::npos);
  }
}

TEST(TorqueMonitor, RefusesBadConfiguration) {
  TorqueMonitorConfig config;
  config.thresholds = Eigen::VectorXd::Ones(6);
  EXPECT_THROW(TorqueMonitor(7, config), InputError);
  config.thresholds = -Eigen::VectorXd::Ones(7);
  EXPECT_THROW(TorqueMonitor(7, config), InputError);
  // The rest of what TorqueMonitorConfig::visit declares holds for a config handed in directly.
  const auto refused = [](TorqueMonitorConfig c, const std::string& words) {
    test::expectInputError([&] { TorqueMonitor(7, c); }, "torque monitor", words);
  };
  TorqueMonitorConfig good;
  TorqueMonitorConfig c = good;
  c.bias = Eigen::VectorXd::Zero(6);
  refused(c, "bias");
  c.bias = Eigen::VectorXd::Zero(7);
  c.bias[2] = std::nan("");
  refused(c, "bias[2]: must be finite");
  c = good;
  c.end_samples = 0;
  refused(c, "end_samples: must be at least 1");
  c = good;
  c.release_fraction = 1.5;
  refused(c, "release_fraction");
  EXPECT_NO_THROW(TorqueMonitor(7, good));
}

}  // namespace
}  // namespace phri
