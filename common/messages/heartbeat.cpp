#include <phri/messages/heartbeat.hpp>

namespace phri {

const char* toString(ServiceHeartbeat::State state) {
  switch (state) {
    case ServiceHeartbeat::State::kStarting: return "starting";
    case ServiceHeartbeat::State::kRunning: return "running";
    case ServiceHeartbeat::State::kDegraded: return "degraded";
    case ServiceHeartbeat::State::kStopping: return "stopping";
  }
  return "unknown";
}

}  // namespace phri
