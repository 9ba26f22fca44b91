#pragma once
/// @file
/// Paces a fixed-rate loop to the wall clock and measures how late each tick starts.

#include <chrono>
#include <cstdint>
#include <vector>

namespace phri {

/// Sleeps until each tick of a fixed period on the monotonic clock (absolute deadlines, so
/// error does not accumulate) and records each tick's lateness — the step jitter. When the loop
/// falls more than `max_lag` periods behind it skips ahead instead of bursting to catch up.
/// Sets the calling thread's timer slack to 1 µs.
class RealtimePacer {
 public:
  explicit RealtimePacer(std::chrono::nanoseconds period, int max_lag = 10);
  /// Blocks until the next tick; returns its lateness in ns (>= 0).
  int64_t wait();
  /// Lateness of every tick so far, ns.
  const std::vector<int64_t>& lateness() const { return lateness_; }
  /// Lateness percentile p in [0, 100] over the ticks so far, ns (0 with no ticks).
  int64_t percentile(double p) const;
  int64_t skipped() const { return skipped_; }

 private:
  std::chrono::nanoseconds period_;
  int max_lag_;
  std::chrono::steady_clock::time_point next_;
  std::vector<int64_t> lateness_;
  int64_t skipped_ = 0;
};

}  // namespace phri
