#pragma once
// What every phri service main shares: logging with timestamps and the service's name,
// SIGINT/SIGTERM to a flag, the wall clock in µs, a 1 Hz heartbeat timer.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <string>

namespace phri::service {

inline std::atomic<bool>& stopRequested() {
  static std::atomic<bool> flag{false};
  return flag;
}

inline void handleSignal(int) { stopRequested().store(true); }

/// Named stderr logger as the default, and SIGINT/SIGTERM ask the loop to stop.
inline void setUp(const std::string& name) {
  auto logger = spdlog::stderr_color_mt(name);
  logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e [%n] %^%l%$ %v");
  spdlog::set_default_logger(logger);
  struct sigaction action {};
  action.sa_handler = handleSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

inline int64_t wallUtime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

/// True once per `period` of wall time (liveness is a wall-clock matter even in lockstep).
class Every {
 public:
  explicit Every(std::chrono::milliseconds period) : period_(period), next_(std::chrono::steady_clock::now()) {}
  bool due() {
    const auto now = std::chrono::steady_clock::now();
    if (now < next_) return false;
    next_ = now + period_;
    return true;
  }

 private:
  std::chrono::milliseconds period_;
  std::chrono::steady_clock::time_point next_;
};

}  // namespace phri::service
