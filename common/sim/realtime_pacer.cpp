#include <phri/sim/realtime_pacer.hpp>

#include <sys/prctl.h>

#include <algorithm>
#include <cmath>
#include <thread>

namespace phri {

RealtimePacer::RealtimePacer(std::chrono::nanoseconds period, int max_lag)
    : period_(period), max_lag_(max_lag), next_(std::chrono::steady_clock::now() + period) {
  lateness_.reserve(1 << 16);
  // Linux delays timer wake-ups by up to 50 µs by default to batch them; at 1 kHz that slack
  // is most of the median lateness, so ask for 1 µs (unprivileged, this thread only).
  prctl(PR_SET_TIMERSLACK, 1000UL, 0, 0, 0);
}

int64_t RealtimePacer::wait() {
  std::this_thread::sleep_until(next_);
  const auto now = std::chrono::steady_clock::now();
  const int64_t late = std::max<int64_t>(0, std::chrono::duration_cast<std::chrono::nanoseconds>(now - next_).count());
  lateness_.push_back(late);
  next_ += period_;
  if (now - next_ > max_lag_ * period_) {  // hopelessly behind: resynchronise
    const int64_t behind = (now - next_) / period_;
    next_ += behind * period_;
    skipped_ += behind;
  }
  return late;
}

int64_t RealtimePacer::percentile(double p) const {
  if (lateness_.empty()) return 0;
  std::vector<int64_t> sorted = lateness_;
  const size_t k = std::min(sorted.size() - 1, static_cast<size_t>(std::floor(p / 100.0 * static_cast<double>(sorted.size() - 1) + 0.5)));
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k), sorted.end());
  return sorted[k];
}

}  // namespace phri
