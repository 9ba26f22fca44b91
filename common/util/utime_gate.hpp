#pragma once
/// @file
/// Admits the messages of a periodic stream (ARM_STATUS) in time order and drops stale and
/// far-future utimes, so one bad timestamp cannot freeze a service's clock.

#include <cstdint>
#include <optional>
#include <string>

namespace phri {

/// A message is admitted when its utime is after the last admitted one by at most `max_jump`.
/// Anything else — a repeat, an older utime, or a jump far ahead — is dropped with a reason,
/// because accepting it would make every later genuine message look stale. A clock that really
/// jumped (a driver restarted, in lockstep from 0 again, or a log replayed from elsewhere) is
/// followed once `confirm` consecutive dropped messages agree with each other (each after the
/// one before by at most `max_jump`): at 100 Hz that is 30 ms of status by default. The same
/// rule heals the stream after a bad utime that was admitted: the genuine messages behind it
/// look stale but agree with each other. The default jump, 10 s, admits a stalled stream
/// resuming and drops a clock that is minutes or hours off.
class UtimeGate {
 public:
  explicit UtimeGate(int64_t max_jump_us = 10'000'000, int confirm = 3) : max_jump_(max_jump_us), confirm_(confirm) {}

  /// Admits `utime` (returns nullopt and advances the clock) or says why it was dropped.
  std::optional<std::string> admit(int64_t utime);
  /// The last admitted utime, if any.
  std::optional<int64_t> last() const { return last_; }
  /// True when the last admit() followed a clock jump.
  bool jumped() const { return jumped_; }

 private:
  int64_t max_jump_;
  int confirm_;
  std::optional<int64_t> last_;
  std::optional<int64_t> candidate_;  // newest dropped utime of a possible new timeline
  int candidate_count_ = 0;
  bool jumped_ = false;
};

}  // namespace phri
