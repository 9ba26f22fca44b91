#include <phri/sim/realtime_pacer.hpp>

#include <sys/prctl.h>

#include <algorithm>
#include <cmath>
#include <thread>

namespace phri {

RealtimePacer::RealtimePacer(std::chrono::nanoseconds period, int max_lag)
    : period_(period), max_lag_(max_lag), next_(std::chrono::steady_clock::now() + period) {
  // Linux delays timer wake-ups by up to 50 µs by default to batch them; at 1 kHz that slack
  // is most of the median lateness, so ask for 1 µs (unprivileged, this thread only).
  prctl(PR_SET_TIMERSLACK, 1000UL, 0, 0, 0);
}

int64_t RealtimePacer::wait() {
  std::this_thread::sleep_until(next_);
  const auto now = std::chrono::steady_clock::now();
  const int64_t late = std::max<int64_t>(0, std::chrono::duration_cast<std::chrono::nanoseconds>(now - next_).count());
  lateness_.add(late);
  next_ += period_;
  if (now - next_ > max_lag_ * period_) {  // hopelessly behind: resynchronise
    const int64_t behind = (now - next_) / period_;
    next_ += behind * period_;
    skipped_ += behind;
  }
  return late;
}

size_t LatenessHistogram::bin(int64_t ns) {
  const int64_t us = std::max<int64_t>(0, ns) / 1000;
  if (us < 1000) return static_cast<size_t>(us);
  if (us < 10'000) return static_cast<size_t>(1000 + (us - 1000) / 10);
  if (us < 1'000'000) return static_cast<size_t>(1900 + (us - 10'000) / 100);
  return kBins - 1;
}

int64_t LatenessHistogram::lowerEdge(size_t bin) {
  const auto b = static_cast<int64_t>(bin);
  if (b < 1000) return 1000 * b;
  if (b < 1900) return 1000 * (1000 + 10 * (b - 1000));
  return 1000 * (10'000 + 100 * (b - 1900));
}

void LatenessHistogram::add(int64_t lateness_ns) {
  ++counts_[bin(lateness_ns)];
  ++count_;
  max_ = std::max(max_, lateness_ns);
}

int64_t LatenessHistogram::percentile(double p) const {
  if (count_ == 0) return 0;
  if (p >= 100.0) return max_;
  // The sample of rank k (0-based, nearest rank), as a sort of every sample would give.
  const auto k = static_cast<int64_t>(std::floor(p / 100.0 * static_cast<double>(count_ - 1) + 0.5));
  int64_t seen = 0;
  for (size_t b = 0; b < kBins; ++b) {
    seen += counts_[b];
    if (seen > k) return std::min(lowerEdge(b), max_);
  }
  return max_;
}

}  // namespace phri
