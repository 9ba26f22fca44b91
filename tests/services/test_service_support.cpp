// The services' drop log (services/service_support.hpp), on a clock the test moves.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "service_support.hpp"

namespace phri {
namespace {

using service::DropLog;
using std::chrono::seconds;

struct Lines {
  std::vector<std::string> all;
  DropLog log{[this](const std::string& line) { all.push_back(line); }, DropLog::Limits{3, seconds(10)}};
};

TEST(DropLog, LogsTheFirstOfAnEpisodeInFullThenOneSummaryPerPeriod) {
  Lines l;
  const auto t0 = DropLog::Clock::now();
  for (int i = 1; i <= 50; ++i) l.log.record("ARM_STATUS", "dropped", "bad " + std::to_string(i), t0 + i * std::chrono::milliseconds(10));
  ASSERT_EQ(l.all.size(), 3u);
  EXPECT_EQ(l.all[0], "dropped (1 so far on ARM_STATUS): bad 1");
  EXPECT_EQ(l.all[2], "dropped (3 so far on ARM_STATUS): bad 3");
  l.log.flush(t0 + seconds(5));
  EXPECT_EQ(l.all.size(), 3u) << "a summary before its period";
  l.log.flush(t0 + seconds(11));
  ASSERT_EQ(l.all.size(), 4u);
  EXPECT_EQ(l.all[3], "47 more dropped on ARM_STATUS (50 so far), the last: bad 50");
  l.log.flush(t0 + seconds(30));
  EXPECT_EQ(l.all.size(), 4u) << "nothing held, nothing to summarize";
  EXPECT_EQ(l.log.total(), 50);
}

TEST(DropLog, AQuietPeriodStartsANewEpisodeLoggedInFull) {
  Lines l;
  const auto t0 = DropLog::Clock::now();
  for (int i = 0; i < 5; ++i) l.log.record("THETA", "dropped", "old", t0);
  l.log.record("THETA", "dropped", "new", t0 + seconds(12));
  ASSERT_EQ(l.all.size(), 5u);
  EXPECT_EQ(l.all[3], "2 more dropped on THETA (5 so far), the last: old") << "the old episode's summary comes first";
  EXPECT_EQ(l.all[4], "dropped (6 so far on THETA): new");
}

TEST(DropLog, ChannelsAreCountedApartAndStopFlushesEverySummary) {
  Lines l;
  const auto t0 = DropLog::Clock::now();
  for (int i = 0; i < 4; ++i) l.log.record("TRAJECTORY", "rejected", "plan " + std::to_string(i), t0);
  l.log.record("HUMAN_WRENCH", "dropped", "no link", t0);
  ASSERT_EQ(l.all.size(), 4u);
  EXPECT_EQ(l.all[3], "dropped (1 so far on HUMAN_WRENCH): no link");
  l.log.flushAll();
  ASSERT_EQ(l.all.size(), 5u);
  EXPECT_EQ(l.all[4], "1 more rejected on TRAJECTORY (4 so far), the last: plan 3");
  EXPECT_EQ(l.log.total(), 5);
}

}  // namespace
}  // namespace phri
