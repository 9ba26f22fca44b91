// Reading a recorded run back from an LCM log.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <phri/arm_status_t.hpp>
#include <phri/interaction_t.hpp>
#include <phri/trajectory_t.hpp>

#include <phri/bus/lcm_arm.hpp>
#include <phri/bus/run_log_reader.hpp>
#include <phri/util/error.hpp>
#include "arm_status_support.hpp"
#include "test_support.hpp"

namespace phri {
namespace {

using test::sample;

/// Writes `msg` to `log` on `channel` as lcm-logger would, its first `datalen` bytes only if
/// given (a truncated message).
template <typename Message>
void writeMessage(lcm::LogFile& log, const std::string& channel, const Message& msg, int datalen = -1) {
  std::vector<uint8_t> bytes(msg.getEncodedSize());
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  lcm::LogEvent event{};
  event.channel = channel;
  event.data = bytes.data();
  event.datalen = datalen < 0 ? static_cast<int32_t>(bytes.size()) : datalen;
  log.writeEvent(&event);
}

TEST(RunLog, ReadsValidMessagesAndCountsMalformedOnes) {
  test::TempDir dir;
  const std::string path = dir.path("run.lcmlog");
  {
    lcm::LogFile log(path, "w");
    const phri::arm_status_t good = lcmio::toLcm(sample(5, Eigen::VectorXd::Zero(7)), std::vector<std::string>(7, "j"));
    writeMessage(log, "ARM_STATUS", good);
    writeMessage(log, "ARM_STATUS", good, 10);  // truncated
    writeMessage(log, "OTHER", good, 10);
  }
  const RunLog run = readRunLog(path, 7);
  EXPECT_EQ(run.arm.size(), 1u);
  EXPECT_EQ(run.arm[0].utime, 5);
  EXPECT_EQ(run.undecodable, 1);
  EXPECT_EQ(readRunLog(path, 6).undecodable, 2);  // the wrong joint count for this arm
  EXPECT_THROW(readRunLog(dir.path("missing.lcmlog"), 7), InputError);
}

TEST(RunLog, KeepsOnePlanPerIdThoughThePlannerSendsItAgain) {
  test::TempDir dir;
  const std::string path = dir.path("run.lcmlog");
  Trajectory line;
  line.joint_names = std::vector<std::string>(7, "j");
  line.times = Eigen::Vector2d(0.0, 1.0);
  line.waypoints = Eigen::MatrixXd::Zero(2, 7);
  {
    lcm::LogFile log(path, "w");
    for (const auto& [plan_id, utime] : std::vector<std::pair<int64_t, int64_t>>{{1, 10}, {1, 20}, {2, 30}, {2, 40}}) {
      writeMessage(log, "TRAJECTORY", lcmio::toLcm(TimedPlan{plan_id, 0, line}, utime));
    }
  }
  const RunLog run = readRunLog(path, 7);
  ASSERT_EQ(run.plans.size(), 2u);
  EXPECT_EQ(run.plans[0].plan_id, 1);
  EXPECT_EQ(run.plans[1].plan_id, 2);
}

TEST(RunLog, ReadsInteractions) {
  test::TempDir dir;
  const std::string path = dir.path("run.lcmlog");
  InteractionEvent push;
  push.utime = 7;
  push.seq = 3;
  push.plan_id = 2;
  push.trajectory_time = 1.5;
  push.u_h = Eigen::VectorXd::LinSpaced(7, 1.0, 7.0);
  push.q = Eigen::VectorXd::Zero(7);
  push.phase = InteractionEvent::Phase::kEnd;
  {
    lcm::LogFile log(path, "w");
    writeMessage(log, "RUN_INTERACTION", lcmio::toLcm(push));
  }
  EXPECT_TRUE(readRunLog(path, 7).interactions.empty());  // another run's channel
  const RunLog run = readRunLog(path, 7, Channels{"RUN_"});
  ASSERT_EQ(run.interactions.size(), 1u);
  EXPECT_EQ(run.interactions[0].seq, 3);
  EXPECT_EQ(run.interactions[0].phase, InteractionEvent::Phase::kEnd);
  EXPECT_EQ(run.interactions[0].u_h, push.u_h);
  EXPECT_EQ(readRunLog(path, 6, Channels{"RUN_"}).undecodable, 1);
}

}  // namespace
}  // namespace phri
