#pragma once
/// @file
/// The HEARTBEAT message (lcmtypes/heartbeat_t.lcm) as a plain value: a service's liveness.

#include <cstdint>
#include <string>

namespace phri {

/// What a service says about itself once a second.
struct ServiceHeartbeat {
  enum class State : int8_t { kStarting = 0, kRunning = 1, kDegraded = 2, kStopping = 3 };
  int64_t utime = 0;  ///< µs, the service's message time (its wall clock before its first message)
  std::string name, host;
  int32_t pid = 0;
  State state = State::kStarting;
  int64_t last_seq_handled = -1;
  std::string detail;
};

/// "starting", "running", "degraded", "stopping".
const char* toString(ServiceHeartbeat::State state);

}  // namespace phri
