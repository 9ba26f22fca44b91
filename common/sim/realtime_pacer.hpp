#pragma once
/// @file
/// Paces a fixed-rate loop to the wall clock and measures how late each tick starts.

#include <array>
#include <chrono>
#include <cstdint>

namespace phri {

/// Lateness counted in bins, so memory stays the same however long the loop runs (a list of
/// every tick grew by 1–2 MB a minute at 2× real time in the soak). Bins are 1 µs wide below
/// 1 ms, 10 µs below 10 ms, 100 µs below 1 s, and one beyond; a percentile is its bin's lower
/// edge, the maximum is exact.
class LatenessHistogram {
 public:
  void add(int64_t lateness_ns);
  /// Percentile p in [0, 100], ns (0 with no samples; p = 100: the exact maximum).
  int64_t percentile(double p) const;
  int64_t count() const { return count_; }

 private:
  static constexpr size_t kBins = 1000 + 900 + 9900 + 1;
  static size_t bin(int64_t ns);
  static int64_t lowerEdge(size_t bin);
  std::array<int64_t, kBins> counts_{};
  int64_t count_ = 0, max_ = 0;
};

/// Sleeps until each tick of a fixed period on the monotonic clock (absolute deadlines, so
/// error does not accumulate) and records each tick's lateness — the step jitter. When the loop
/// falls more than `max_lag` periods behind it skips ahead instead of bursting to catch up.
/// Sets the calling thread's timer slack to 1 µs.
class RealtimePacer {
 public:
  explicit RealtimePacer(std::chrono::nanoseconds period, int max_lag = 10);
  /// Blocks until the next tick; returns its lateness in ns (>= 0).
  int64_t wait();
  /// Lateness percentile p in [0, 100] over the ticks so far, ns (0 with no ticks).
  int64_t percentile(double p) const { return lateness_.percentile(p); }
  int64_t skipped() const { return skipped_; }

 private:
  std::chrono::nanoseconds period_;
  int max_lag_;
  std::chrono::steady_clock::time_point next_;
  LatenessHistogram lateness_;
  int64_t skipped_ = 0;
};

}  // namespace phri
