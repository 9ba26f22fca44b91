// The pacer's lateness histogram: constant memory, percentiles as a sort would give them to
// within a bin.
#include <gtest/gtest.h>

#include <phri/sim/realtime_pacer.hpp>

namespace phri {
namespace {

TEST(LatenessHistogram, PercentilesAreThoseOfTheSamplesToWithinABin) {
  LatenessHistogram h;
  EXPECT_EQ(h.percentile(50), 0);
  for (int i = 0; i < 1000; ++i) h.add(int64_t{1000} * i);  // 0 … 999 µs, 1 µs apart
  EXPECT_EQ(h.count(), 1000);
  EXPECT_EQ(h.percentile(0), 0);
  EXPECT_EQ(h.percentile(50), 500'000);   // rank 500 of 0 … 999
  EXPECT_EQ(h.percentile(99), 989'000);
  EXPECT_EQ(h.percentile(100), 999'000);  // the maximum, exact
  h.add(3'456'789);                        // 3.457 ms: a 10 µs bin
  h.add(250'000'000);                      // 250 ms: a 100 µs bin
  EXPECT_EQ(h.percentile(100), 250'000'000);
  EXPECT_EQ(h.percentile(99.95), 3'450'000);
}

TEST(LatenessHistogram, HugeAndNegativeLatenessesStayInTheEndBins) {
  LatenessHistogram h;
  h.add(-5);
  h.add(int64_t{1} << 50);
  EXPECT_EQ(h.percentile(0), 0);
  EXPECT_EQ(h.percentile(100), int64_t{1} << 50);
}

}  // namespace
}  // namespace phri
