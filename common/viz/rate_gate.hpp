#pragma once
/// @file
/// At most `hz` openings per second of the caller's clock: phri-viz sends ARM_STATUS (100 Hz
/// and more on a fast replay) to the page at ≤ 30 Hz. The caller keeps what it holds back and
/// offers it again (ViewState keeps the latest status), so the last status always gets out.

#include <chrono>

#include <phri/util/error.hpp>

namespace phri::viz {

class RateGate {
 public:
  using Clock = std::chrono::steady_clock;
  explicit RateGate(double hz) {
    if (!(hz > 0.0 && hz <= 1000.0)) throw InputError("rate gate", "rate must be in (0, 1000] Hz");
    period_ = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / hz));
  }
  /// True (and the gate closes for one period) when a period has passed since the last opening.
  bool open(Clock::time_point now) {
    if (opened_ && now - last_ < period_) return false;
    opened_ = true;
    last_ = now;
    return true;
  }

 private:
  Clock::duration period_{};
  Clock::time_point last_{};
  bool opened_ = false;
};

}  // namespace phri::viz
